// The fsmc controller: sliding surface (Ackermann's formula) against the eigenvalues of the sliding motion, the
// gain adaptation law in closed form, the fuzzy gain scheduler against hand-computed values, chattering with and
// without the scheduler, the tuned defaults, the acceptance scenario and the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../baselines1_test_util.hpp"
#include "control/lti.hpp"
#include "controllers/fsmc/fsmc.hpp"

using namespace ipbench;
using ipbench::test::configure;

namespace {

controllers::FsmcController& fsmc(const test::TestController& cc) {
  return dynamic_cast<controllers::FsmcController&>(*cc.controller);
}

bool contains(const Eigen::VectorXcd& v, std::complex<double> z, double tol) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::abs(v(i) - z) < tol * (1 + std::abs(z))) return true;
  return false;
}

}  // namespace

TEST(FsmcSurface, AckermannSurfaceGivesTheSlidingPoles) {
  for (const std::string preset : {"paper", "ctms"}) {
    auto cc = configure("fsmc", preset, "{sliding_poles: [[-2, 1.5], [-2, -1.5], [-7, 0]], reaching_rate_per_s: 12}");
    const Eigen::Matrix4d A = cc.context.plant.A;
    const Eigen::Vector4d B = cc.context.plant.B.col(0);
    const Eigen::RowVector4d c = fsmc(cc).surface();
    EXPECT_NEAR(c.dot(B), 1.0, 1e-9);
    // On s = 0 with the equivalent control u = -c A x: x' = (I - B c) A x, whose eigenvalues are the sliding poles
    // and 0 (the direction B, off the surface).
    const Eigen::VectorXcd sliding = control::sorted_eigenvalues((Eigen::Matrix4d::Identity() - B * c) * A);
    for (auto z : {std::complex<double>(-2, 1.5), std::complex<double>(-2, -1.5), std::complex<double>(-7, 0),
                   std::complex<double>(0, 0)})
      EXPECT_TRUE(contains(sliding, z, 1e-6)) << preset << " " << z << "\n" << sliding;
    // The linear part u = -(c A + eta c) x puts the fourth pole at -eta.
    const Eigen::MatrixXd K = ipbench::test::gain(cc, "linear_part_K");
    const Eigen::VectorXcd cl = control::sorted_eigenvalues(A - B * K);
    EXPECT_TRUE(contains(cl, -12.0, 1e-6)) << cl;
    EXPECT_TRUE(contains(cl, {-7, 0}, 1e-6)) << cl;
  }
}

TEST(FsmcAdaptation, GainFollowsTheDiscreteLawInClosedForm) {
  controllers::FsmcSwitching sw;
  sw.boundary_layer = 0.02;
  sw.gain_min_N = 0.1;
  sw.gain_max_N = 1.0;
  sw.adaptation_rate_Nps = 9.0;
  const double T = 0.01;
  // |s| = 2 phi: alpha' = gamma (2 - 1) = 9 N/s, so alpha_k = min(0.1 + 0.09 k, 1).
  double a = 0.1;
  for (int k = 1; k <= 15; ++k) {
    a = controllers::fsmc_adapt_gain(a, -0.04, sw, T);
    EXPECT_NEAR(a, std::min(0.1 + 0.09 * k, 1.0), 1e-12) << k;
  }
  // On the surface alpha' = -gamma: back down by 0.09 N per period to the floor.
  for (int k = 1; k <= 15; ++k) {
    a = controllers::fsmc_adapt_gain(a, 0.0, sw, T);
    EXPECT_NEAR(a, std::max(1.0 - 0.09 * k, 0.1), 1e-12) << k;
  }
  // At the edge of the layer it holds.
  EXPECT_NEAR(controllers::fsmc_adapt_gain(0.5, 0.02, sw, T), 0.5, 1e-15);
}

TEST(FsmcAdaptation, ControllerAdaptsWithTheSlidingVariableItComputes) {
  auto cc = configure("fsmc", "ctms");
  controllers::FsmcController& c = fsmc(cc);
  controllers::FsmcSwitching sw;
  sw.boundary_layer = ipbench::test::scalar(cc, "boundary_layer_Ns");
  sw.gain_min_N = ipbench::test::scalar(cc, "gain_min_N");
  sw.gain_max_N = ipbench::test::scalar(cc, "gain_max_N");
  sw.adaptation_rate_Nps = ipbench::test::scalar(cc, "adaptation_rate_Nps");
  double alpha = sw.gain_min_N;
  EXPECT_DOUBLE_EQ(c.switching_gain(), alpha);
  for (int k = 0; k < 100; ++k) {
    const double y[2] = {0.0, k < 30 ? 0.02 : 0.0};  // a held angle, then back to zero
    StepInput in;
    in.y = y;
    in.num_outputs = 2;
    double u = 0;
    ASSERT_EQ(c.compute(in, u), StepStatus::ok);
    alpha = controllers::fsmc_adapt_gain(alpha, c.last_s(), sw, 0.01);
    EXPECT_NEAR(c.switching_gain(), alpha, 1e-12) << k;
  }
}

TEST(FsmcScheduler, KappaMatchesHandComputedInference) {
  auto cc = configure("fsmc", "paper");
  controllers::FsmcController& c = fsmc(cc);
  // s_n = 0.5: Z 0.5, P 0.5; s_dot_n = 0: Z 1. (Z,Z) -> S (0) 0.5, (P,Z) -> B (1) 0.5: kappa = 0.5.
  EXPECT_NEAR(c.kappa(0.5, 0.0), 0.5, 1e-9);
  // s_dot_n = 0.5 too: (Z,Z) S .25, (Z,P) M (0.5) .25, (P,Z) B .25, (P,P) B .25: 0.125 + 0.25 + 0.25 = 0.625.
  EXPECT_NEAR(c.kappa(0.5, 0.5), 0.625, 1e-9);
  // Approaching the surface from above (s > 0, s_dot < 0): (P,N) -> M.
  EXPECT_NEAR(c.kappa(1.5, -1.5), 0.5, 1e-9);
  EXPECT_NEAR(c.kappa(0.0, 0.0), 0.0, 1e-9);   // on the surface at rest: no switching
  EXPECT_NEAR(c.kappa(-2.0, -2.0), 1.0, 1e-9);  // far and moving away: full gain
  EXPECT_NEAR(c.kappa(-7.0, -9.0), 1.0, 1e-9);  // beyond the ranges: clamped
}

TEST(FsmcController, KeepsThetaWithinTheStableRangeThroughImpulse1N) {
  for (const std::string preset : {"paper", "ctms"}) ipbench::test::expect_impulse_acceptance("fsmc", preset);
}

TEST(FsmcController, FuzzySchedulerReducesChattering) {
  // Total variation of u (metrics' chattering measure) with the fuzzy scheduler vs kappa = 1, same noise.
  for (const std::string preset : {"paper", "ctms"}) {
    const sim::RunResult fz = ipbench::test::run_scenario("impulse_1N.yaml", "fsmc", preset);
    const sim::RunResult plain = ipbench::test::run_scenario("impulse_1N.yaml", "fsmc", preset,
                                                             {"controllers.fsmc.switching.fuzzy_gain=false"});
    EXPECT_LT(fz.metrics.total_variation_u, plain.metrics.total_variation_u) << preset;
    EXPECT_EQ(plain.failure, sim::FailureReason::none);
  }
}

TEST(FsmcController, BadBlocksAndRuleBasesAreConfigErrors) {
  const std::vector<std::string> bad = {
      "{sliding_poles: [[1, 0], [-2, 0], [-3, 0]]}",       // unstable sliding motion
      "{sliding_poles: [[-1, 1], [-2, 0], [-3, 0]]}",      // complex pole without its conjugate
      "{sliding_poles: [[-1, 0], [-2, 0]]}",               // wrong shape
      "{reaching_rate_per_s: 0}",
      "{switching: {gain_min_N: 2, gain_max_N: 1}}",
      "{switching: {boundary_layer_Ns: -0.1}}",
      "{switching: {fuzzy_gain: sometimes}}",
      "{estimator: {measurement_noise: [1, 2, 3]}}",
      "{extra: 1}",
  };
  for (const auto& b : bad) {
    try {
      configure("fsmc", "paper", b);
      ADD_FAILURE() << "accepted " << b;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("fsmc_test.yaml:"), std::string::npos) << e.what();
    }
  }
  // A scheduler whose output leaves [0, 1].
  std::string text = controllers::builtin_fsmc_rule_base().text;
  const std::string from = "term: B Triangle 0.500 1.000 1.500";
  text.replace(text.find(from), from.size(), "term: B Triangle 1.500 2.000 2.500");
  text.replace(text.find("range: -0.500 1.500"), 19, "range: -0.500 2.500");
  const std::filesystem::path dir(IPBENCH_TEST_TMP);
  std::filesystem::create_directories(dir);
  const std::string path = ipbench::test::write_text((dir / "gain_out_of_range.fll").string(), text);
  try {
    configure("fsmc", "paper", "{rule_base: " + path + "}");
    ADD_FAILURE() << "accepted a gain above 1";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": rule base: the gain output must stay in [0, 1]", 0), 0u) << e.what();
  }
  // A syntax error names the line.
  std::string broken = controllers::builtin_fsmc_rule_base().text;
  broken.replace(broken.find("lock-range: true"), 16, "lock-range: perhaps");
  const std::string bpath = ipbench::test::write_text((dir / "broken.fll").string(), broken);
  try {
    configure("fsmc", "paper", "{rule_base: " + bpath + "}");
    ADD_FAILURE() << "accepted a broken rule base";
  } catch (const ConfigError& e) {
    const int line = 1 + static_cast<int>(std::count(broken.begin(), broken.begin() + broken.find("perhaps"), '\n'));
    EXPECT_EQ(std::string(e.what()).rfind(bpath + ":" + std::to_string(line) + ":", 0), 0u) << e.what();
  }
}
