// The hinf controller as configured from YAML: the F -> theta H-infinity norm that `design --json` reports against
// a frequency sweep of the loop built from `linearize` and the reported state space, the gamma it reports, the
// LQG limit of its weights, the impulse_1N acceptance run, and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "common/controller_test_helpers.hpp"
#include "control/hinf.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "controllers/hinf/hinf.hpp"

using namespace ipbench;
using test::configure;
using test::gain;
using test::scalar;

namespace {

using cd = std::complex<double>;

/// theta / F of the loop x' = A x + B (u + F), y = C x, u = K(s) y, at s = jw, from the matrices alone.
cd theta_over_force(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                    const Eigen::MatrixXd& Ak, const Eigen::MatrixXd& Bk, const Eigen::MatrixXd& Ck,
                    const Eigen::MatrixXd& Dk, double w) {
  const Eigen::Index nk = Ak.rows();
  const cd jw(0.0, w);
  const Eigen::MatrixXcd Kjw = Ck.cast<cd>() *
                                   (jw * Eigen::MatrixXcd::Identity(nk, nk) - Ak.cast<cd>()).partialPivLu().solve(
                                       Bk.cast<cd>()) +
                               Dk.cast<cd>();
  const Eigen::MatrixXcd M = jw * Eigen::MatrixXcd::Identity(4, 4) - A.cast<cd>() - B.cast<cd>() * Kjw * C.cast<cd>();
  return M.partialPivLu().solve(B.cast<cd>())(2, 0);
}

/// Peak of |theta / F| over a dense log grid (1e-3 .. 1e3 rad/s, 6000 points) refined by golden sections.
double sweep_peak(const std::function<double(double)>& g) {
  const int N = 6000;
  double best = g(0.0);
  int best_i = -1;
  const auto w_of = [&](int i) { return std::pow(10.0, -3.0 + 6.0 * i / N); };
  for (int i = 0; i <= N; ++i)
    if (const double v = g(w_of(i)); v > best) best = v, best_i = i;
  if (best_i < 0) return best;
  double a = w_of(std::max(0, best_i - 1)), b = w_of(std::min(N, best_i + 1));
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int k = 0; k < 80; ++k) {
    const double c = b - phi * (b - a), d = a + phi * (b - a);
    if (g(c) > g(d)) b = d;
    else a = c;
  }
  return std::max(best, g(0.5 * (a + b)));
}

}  // namespace

TEST(HinfController, DesignJsonNormMatchesASweepOfTheLinearizedLoop) {
  for (const std::string preset : {"paper", "ctms"}) {
    for (const std::string model : {"analytic", "mujoco"}) {
      SCOPED_TRACE(preset + ", design model " + model);
      const auto c = configure("hinf", preset, "{}", {"plant.design_model=" + model});
      const nlohmann::json j = test::design_json(c.cc);
      const nlohmann::json lin = test::linearize_json(preset)[model];
      const Eigen::MatrixXd A = test::matrix_from_json(lin["A"]), B = test::matrix_from_json(lin["B"]);
      Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 4);
      C(0, 0) = 1.0;
      C(1, 2) = 1.0;
      const auto& ss = j["state_space"];
      const Eigen::MatrixXd Ak = test::matrix_from_json(ss["A"]), Bk = test::matrix_from_json(ss["B"]),
                            Ck = test::matrix_from_json(ss["C"]), Dk = test::matrix_from_json(ss["D"]);
      ASSERT_EQ(j["state_space_input"], nlohmann::json({"x", "theta"}));
      // The loop is stable.
      control::StateSpace plant{A, B, C, Eigen::MatrixXd::Zero(2, 1)};
      const control::StateSpace K{Ak, Bk, Ck, Dk};
      EXPECT_LT(control::sorted_eigenvalues(control::closed_loop_matrix(plant, K)).real().maxCoeff(), 0.0);
      // The reported norm against the sweep (the issue asks for 1 %).
      ASSERT_TRUE(j["hinf_norm_F_to_theta"].is_number());
      const double reported = j["hinf_norm_F_to_theta"].get<double>();
      const double swept = sweep_peak([&](double w) { return std::abs(theta_over_force(A, B, C, Ak, Bk, Ck, Dk, w)); });
      EXPECT_NEAR(reported, swept, 1e-3 * swept);
      EXPECT_NEAR(std::abs(theta_over_force(A, B, C, Ak, Bk, Ck, Dk,
                                            j["hinf_norm_F_to_theta_peak_rad_s"].get<double>())),
                  reported, 1e-6 * reported);
    }
  }
}

TEST(HinfController, ReportsTheGammaIteration) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("hinf", preset);
    const DesignReport r = c.report();
    const double gamma = scalar(r, "gamma"), opt = scalar(r, "gamma_opt"), lo = scalar(r, "gamma_infeasible");
    EXPECT_NEAR(gamma, 1.1 * opt, 1e-12 * opt) << preset;
    EXPECT_LE(opt / lo - 1.0, 1e-3 + 1e-12) << preset;
    EXPECT_LE(scalar(r, "gamma_achieved"), gamma) << preset;
    EXPECT_GE(scalar(r, "gamma_achieved"), lo) << preset;
    EXPECT_LT(scalar(r, "sampled_loop_spectral_radius"), 1.0) << preset;
    EXPECT_TRUE(r.warnings.empty()) << preset;
    // Independently: the generalized plant of the configured weights, closed with the reported controller.
    const control::GeneralizedPlant P = controllers::HinfController::generalized_plant(
        c.cc.context.plant, c.cc.context.output_matrix, gain(r, "Q"), gain(r, "R")(0, 0),
        gain(r, "disturbance_intensity")(0, 0), gain(r, "noise_intensity"));
    const control::StateSpace cl = control::lower_lft(P, *r.state_space);
    EXPECT_NEAR(control::hinf_norm(cl).value, scalar(r, "gamma_achieved"), 1e-6 * gamma) << preset;
  }
}

TEST(HinfController, HugeMarginGivesTheLqrControllersLqg) {
  // gamma -> inf: the central controller is the LQG controller of controllers/lqr with the same weights.
  for (const std::string preset : {"paper", "ctms"}) {
    const auto h = configure("hinf", preset, "{gamma_margin: 1.0e6}");
    const auto l = configure("lqr", preset);
    const control::StateSpace K = *h.report().state_space;  // copy: report() returns by value
    const control::StateSpace L = *l.report().state_space;
    for (double w : {0.01, 0.3, 1.0, 5.0, 30.0, 300.0}) {
      const auto resp = [w](const control::StateSpace& s) -> Eigen::MatrixXcd {
        const Eigen::Index n = s.A.rows();
        return s.C.cast<cd>() * (cd(0, w) * Eigen::MatrixXcd::Identity(n, n) - s.A.cast<cd>()).partialPivLu().solve(
                                    s.B.cast<cd>()) +
               s.D.cast<cd>();
      };
      EXPECT_LT((resp(K) - resp(L)).norm(), 1e-4 * resp(L).norm()) << preset << " w = " << w;
    }
  }
}

TEST(HinfController, KeepsThetaInTheStableRangeThroughImpulse1N) {
  for (const std::string preset : {"paper", "ctms"}) test::expect_impulse_ok(test::run_impulse("hinf", preset), preset);
}

TEST(HinfController, BadBlocksAreConfigErrors) {
  EXPECT_THROW(configure("hinf", "paper", "{R: 0}"), ConfigError);
  EXPECT_THROW(configure("hinf", "paper", "{Q: {diag: [1, 0, -1, 0]}}"), ConfigError);
  EXPECT_THROW(configure("hinf", "paper", "{Q: [1, 2, 3]}"), ConfigError);
  EXPECT_THROW(configure("hinf", "paper", "{noise_intensity: [1.0e-4, 1.0e-4, 1.0e-4]}"), ConfigError);
  EXPECT_THROW(configure("hinf", "paper", "{noise_intensity: [1.0e-4, 0]}"), ConfigError);
  EXPECT_THROW(configure("hinf", "paper", "{disturbance_intensity: -1}"), ConfigError);
  EXPECT_THROW(configure("hinf", "paper", "{gamma_margin: -0.1}"), ConfigError);
  EXPECT_THROW(configure("hinf", "paper", "{gamma_rel_tol: 0}"), ConfigError);
  EXPECT_THROW(configure("hinf", "paper", "{extra: 1}"), ConfigError);
  // Nothing weighted but u: (A3) fails (the unstable pole is invisible in z) -> a design error reported as bad input.
  EXPECT_THROW(configure("hinf", "paper", "{Q: {diag: [0, 0, 0, 0]}}"), ConfigError);
}

TEST(HinfController, DefaultsAreEchoed) {
  const auto c = configure("hinf", "ctms");
  EXPECT_DOUBLE_EQ(c.cc.resolved_block["gamma_margin"].as<double>(), 0.1);
  EXPECT_DOUBLE_EQ(c.cc.resolved_block["R"].as<double>(), 1.0);
}
