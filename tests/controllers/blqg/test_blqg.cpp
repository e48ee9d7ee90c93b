// The blqg controller: the strict-feedback coordinates, the backstepping Lyapunov identity on the linear model, the
// outer LQR, the gain rule, the rigid-body constants it identifies, the nonlinear law's linearization, the LQG
// separation of the linear variant, the impulse_1N acceptance run, and its errors.
#include <gtest/gtest.h>

#include <cmath>

#include "common/controller_test_helpers.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "controllers/blqg/blqg.hpp"

using namespace ipbench;
using controllers::BlqgController;
using test::configure;
using test::gain;
using test::scalar;

namespace {

const BlqgController& blqg(const test::Configured& c) { return dynamic_cast<const BlqgController&>(*c.cc.controller); }

}  // namespace

TEST(BlqgController, CoordinatesFormAStrictFeedbackChain) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("blqg", preset);
    const control::StateSpace& p = c.cc.context.plant;
    const Eigen::Matrix4d T = blqg(c).T();
    const Eigen::Matrix4d Axi = T * p.A * T.inverse();
    const Eigen::Vector4d Bxi = T * p.B.col(0);
    const double g = c.model->parameters().gravity_mps2;
    // zeta' = eta, eta' = -g theta, theta' = omega, and u reaches only omega'.
    Eigen::Matrix<double, 3, 4> chain;
    chain << 0, 1, 0, 0, 0, 0, -g, 0, 0, 0, 0, 1;
    EXPECT_LT((Axi.topRows(3) - chain).norm(), 1e-12 * p.A.norm()) << preset;
    EXPECT_LT(Bxi.head<3>().norm(), 1e-12 * Bxi.norm()) << preset;
    // lambda = (I + m l^2) / (m l) from the physical parameters.
    const auto q = c.model->parameters();
    const double ml = q.pole_mass_kg * q.pole_com_length_m;
    EXPECT_NEAR(scalar(c.report(), "lambda_m"), (q.pole_inertia_kgm2 + ml * q.pole_com_length_m) / ml, 1e-12) << preset;
  }
}

TEST(BlqgController, BacksteppingLyapunovFunctionDecreasesAsDesigned) {
  // V = xi_o^T Po xi_o + Ro (z3^2 + z4^2) along the linear closed loop x' = (A - B K) x:
  // V' = -xi_o^T (Qo + Ko^T Ro Ko) xi_o - 2 Ro (c3 z3^2 + c4 z4^2), checked as a matrix identity in xi coordinates.
  for (const std::string preset : {"paper", "ctms"}) {
    for (const std::string last : {"nonlinear", "linear"}) {
      const auto c = configure("blqg", preset, "{backstepping: {last_step: " + last + "}}");
      const BlqgController& k = blqg(c);
      const control::StateSpace& p = c.cc.context.plant;
      const Eigen::Matrix4d T = k.T();
      const Eigen::Matrix4d Acl = T * (p.A - p.B * k.K()) * T.inverse();
      const Eigen::Matrix4d W = k.lyapunov_matrix();
      Eigen::Matrix<double, 2, 4> E = Eigen::Matrix<double, 2, 4>::Zero();
      E(0, 0) = E(1, 1) = 1.0;
      const Eigen::Matrix4d M = E.transpose() * (k.Qo() + k.Ko().transpose() * k.Ro() * k.Ko()) * E +
                                2.0 * k.Ro() * k.c3() * k.z3_row().transpose() * k.z3_row() +
                                2.0 * k.Ro() * k.c4() * k.z4_row().transpose() * k.z4_row();
      EXPECT_LT((Acl.transpose() * W + W * Acl + M).norm(), 1e-9 * M.norm()) << preset << " " << last;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(W).eigenvalues().minCoeff(), 0.0) << preset;
      EXPECT_LT(control::sorted_eigenvalues(p.A - p.B * k.K()).real().maxCoeff(), 0.0) << preset;
    }
  }
}

TEST(BlqgController, OuterLqrAndGainRule) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("blqg", preset);
    const BlqgController& k = blqg(c);
    const control::StateSpace& p = c.cc.context.plant;
    const double g = c.model->parameters().gravity_mps2;
    Eigen::MatrixXd Ao(2, 2), Bo(2, 1);
    Ao << 0, 1, 0, 0;
    Bo << 0, -g;
    const Eigen::MatrixXd Ro = Eigen::MatrixXd::Constant(1, 1, k.Ro());
    EXPECT_LT(control::care_residual(Ao, Bo, k.Qo(), Ro, k.Po()), 1e-9 * k.Po().norm()) << preset;
    EXPECT_LT((k.Ko() - (Bo.transpose() * k.Po() / k.Ro())).norm(), 1e-9 * k.Ko().norm()) << preset;
    // c3 = c4 = c with b4 * 1 N / (1 + c^2) = 0.01 rad.
    const double b4 = p.B(3, 0);
    EXPECT_NEAR(b4 * 1.0 / (1.0 + k.c3() * k.c4()), 0.01, 1e-12) << preset;
  }
}

TEST(BlqgController, IdentifiesTheRigidBodyConstantsOfThePreset) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("blqg", preset);
    const auto id = blqg(c).identified();
    const auto q = c.model->parameters();
    EXPECT_NEAR(id.total_mass_kg, q.cart_mass_kg + q.pole_mass_kg, 1e-12) << preset;
    EXPECT_NEAR(id.ml_kgm, q.pole_mass_kg * q.pole_com_length_m, 1e-12) << preset;
    EXPECT_NEAR(id.gravity_mps2, q.gravity_mps2, 1e-12) << preset;
    EXPECT_NEAR(id.damping_Nspm, q.cart_damping_Nspm, 1e-12) << preset;
  }
}

TEST(BlqgController, NonlinearLawLinearizesToTheLinearOne) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("blqg", preset);
    const BlqgController& k = blqg(c);
    ASSERT_TRUE(k.nonlinear());
    EXPECT_EQ(k.law(Eigen::Vector4d::Zero()), 0.0);
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6;
      Eigen::Vector4d e = Eigen::Vector4d::Zero();
      e(i) = h;
      const double fd = (k.law(e) - k.law(-e)) / (2 * h);
      EXPECT_NEAR(fd, -k.K()(i), 1e-6 * k.K().cwiseAbs().maxCoeff()) << preset << " " << i;
    }
    // Away from upright the nonlinear correction is there (and odd in the state).
    const Eigen::Vector4d e(0.0, 0.0, 0.3, 0.5);
    EXPECT_GT(std::abs(k.law(e) + k.K().dot(e)), 1e-3 * std::abs(k.K().dot(e))) << preset;
    EXPECT_NEAR(k.law(-e), -k.law(e), 1e-9 * std::abs(k.law(e))) << preset;
  }
}

TEST(BlqgController, LinearVariantIsAnLqgLoopWithSeparatedPoles) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("blqg", preset, "{backstepping: {last_step: linear}}");
    const DesignReport r = c.report();
    ASSERT_TRUE(r.state_space.has_value());
    const nlohmann::json j = test::design_json(c.cc);
    const nlohmann::json lin = test::linearize_json(preset)["analytic"];
    control::StateSpace plant{test::matrix_from_json(lin["A"]), test::matrix_from_json(lin["B"]),
                              c.cc.context.output_matrix, Eigen::MatrixXd::Zero(2, 1)};
    const control::StateSpace K{test::matrix_from_json(j["state_space"]["A"]), test::matrix_from_json(j["state_space"]["B"]),
                                test::matrix_from_json(j["state_space"]["C"]), test::matrix_from_json(j["state_space"]["D"])};
    const Eigen::VectorXcd cl = control::sorted_eigenvalues(control::closed_loop_matrix(plant, K));
    EXPECT_LT(cl.real().maxCoeff(), 0.0) << preset;
    // Separation: regulator poles eig(A - B K) and estimator poles eig(A - L C), the latter of design_kalman.
    const control::KalmanDesign kf = control::design_kalman(plant.A, plant.B, plant.C, gain(r, "process_noise"),
                                                            gain(r, "measurement_noise"));
    EXPECT_LT((gain(r, "L") - kf.L).norm(), 1e-9 * kf.L.norm());
    Eigen::MatrixXd both = Eigen::MatrixXd::Zero(8, 8);
    both.topLeftCorner(4, 4) = plant.A - plant.B * gain(r, "K");
    both.bottomRightCorner(4, 4) = plant.A - kf.L * plant.C;
    const Eigen::VectorXcd sep = control::sorted_eigenvalues(both);
    for (int i = 0; i < 8; ++i) EXPECT_LT(std::abs(cl(i) - sep(i)), 1e-6 * (1 + std::abs(sep(i)))) << preset;
    EXPECT_TRUE(j["hinf_norm_F_to_theta"].is_number());
    // The default (nonlinear) variant reports no LTI form but the same gain.
    const auto n = configure("blqg", preset);
    EXPECT_FALSE(n.report().state_space.has_value());
    EXPECT_LT((gain(n.report(), "K") - gain(r, "K")).norm(), 1e-12 * gain(r, "K").norm());
  }
}

TEST(BlqgController, KeepsThetaInTheStableRangeThroughImpulse1N) {
  for (const std::string preset : {"paper", "ctms"}) {
    test::expect_impulse_ok(test::run_impulse("blqg", preset), preset);
    test::expect_impulse_ok(test::run_impulse("blqg", preset, {"controllers.blqg.backstepping.last_step=linear"}),
                            preset + " linear");
  }
}

TEST(BlqgController, BadBlocksAreConfigErrors) {
  EXPECT_THROW(configure("blqg", "paper", "{outer_lqr: {R: 0}}"), ConfigError);
  EXPECT_THROW(configure("blqg", "paper", "{outer_lqr: {Q: {diag: [0, 1]}}}"), ConfigError);
  EXPECT_THROW(configure("blqg", "paper", "{outer_lqr: {Q: [1, 2, 3]}}"), ConfigError);
  EXPECT_THROW(configure("blqg", "paper", "{backstepping: {theta_per_newton_rad: 0}}"), ConfigError);
  EXPECT_THROW(configure("blqg", "paper", "{backstepping: {last_step: quadratic}}"), ConfigError);
  EXPECT_THROW(configure("blqg", "paper", "{estimator: {process_noise: -1}}"), ConfigError);
  EXPECT_THROW(configure("blqg", "paper", "{gains: {c: 3}}"), ConfigError);
}
