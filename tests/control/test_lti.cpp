#include "control/lti.hpp"
#include "presets.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <stdexcept>

using namespace ipbench::control;

namespace {

using ipbench::test::ctms;

}  // namespace

TEST(Lti, ZohDoubleIntegratorClosedForm) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  for (double dt : {1e-3, 0.01, 0.5, 2.0}) {
    const DiscreteSystem d = zoh_discretize(A, B, dt);
    Eigen::MatrixXd Ad(2, 2), Bd(2, 1);
    Ad << 1, dt, 0, 1;
    Bd << dt * dt / 2, dt;
    EXPECT_LT((d.Ad - Ad).norm(), 1e-14) << "dt = " << dt;
    EXPECT_LT((d.Bd - Bd).norm(), 1e-14) << "dt = " << dt;
  }
}

TEST(Lti, ZohScalarClosedForm) {
  const double a = -3.0, b = 2.0, dt = 0.1;
  const DiscreteSystem d =
      zoh_discretize(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b), dt);
  EXPECT_NEAR(d.Ad(0, 0), std::exp(a * dt), 1e-15);
  EXPECT_NEAR(d.Bd(0, 0), b * (std::exp(a * dt) - 1) / a, 1e-15);
}

TEST(Lti, ZohRejectsNonPositivePeriod) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_THROW(zoh_discretize(A, A, 0.0), std::invalid_argument);
  EXPECT_THROW(continuous_from_discrete(A, -1.0), std::invalid_argument);
}

TEST(Lti, ContinuousFromDiscreteRecoversCartPole) {
  for (const auto& p : {CartPoleParameters{}, ctms()}) {
    const Eigen::MatrixXd A = analytic_cartpole(p).A;
    for (double dt : {1e-3, 0.01, 0.05}) {
      const Eigen::MatrixXd Ad = (A * dt).exp();
      EXPECT_LT((continuous_from_discrete(Ad, dt) - A).cwiseAbs().maxCoeff(), 1e-8) << "dt = " << dt;
      EXPECT_LT((zoh_discretize(A, analytic_cartpole(p).B, dt).Ad - Ad).norm(), 1e-12);
    }
  }
}

TEST(Lti, StaticGainClosedLoopIsAMinusBK) {
  const StateSpace plant = analytic_cartpole(ctms());
  Eigen::MatrixXd K(1, 4);
  K << -1.0, -2.5, 30.0, 4.0;
  StateSpace gain;
  gain.A = Eigen::MatrixXd::Zero(0, 0);
  gain.B = Eigen::MatrixXd::Zero(0, 4);
  gain.C = Eigen::MatrixXd::Zero(1, 0);
  gain.D = -K;
  const Eigen::MatrixXd Acl = closed_loop_matrix(plant, gain);
  EXPECT_LT((Acl - (plant.A - plant.B * K)).norm(), 1e-14);
}

TEST(Lti, DynamicControllerInterconnection) {
  // Scalar plant x' = a x + b u, y = x with integral controller xc' = y, u = kc xc + kd y.
  StateSpace plant{Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Constant(1, 1, 3.0),
                   Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Zero(1, 1)};
  StateSpace ctrl{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Constant(1, 1, 1.0),
                  Eigen::MatrixXd::Constant(1, 1, -0.5), Eigen::MatrixXd::Constant(1, 1, -4.0)};
  Eigen::Matrix2d expected;
  expected << 2.0 + 3.0 * -4.0, 3.0 * -0.5, 1.0, 0.0;
  EXPECT_LT((closed_loop_matrix(plant, ctrl) - expected).norm(), 1e-15);
}

TEST(Lti, ClosedLoopRejectsMismatchedController) {
  const StateSpace plant = analytic_cartpole({});
  StateSpace gain;
  gain.A = Eigen::MatrixXd::Zero(0, 0);
  gain.B = Eigen::MatrixXd::Zero(0, 2);
  gain.C = Eigen::MatrixXd::Zero(1, 0);
  gain.D = Eigen::MatrixXd::Zero(1, 2);
  EXPECT_THROW(closed_loop_matrix(plant, gain), std::invalid_argument);
}

TEST(Lti, SortedEigenvaluesOrder) {
  Eigen::MatrixXd M(4, 4);
  M << 3, 0, 0, 0,
       0, -1, 2, 0,
       0, -2, -1, 0,
       0, 0, 0, -5;
  const Eigen::VectorXcd ev = sorted_eigenvalues(M);
  ASSERT_EQ(ev.size(), 4);
  EXPECT_NEAR(ev(0).real(), -5, 1e-12);
  EXPECT_NEAR(ev(1).real(), -1, 1e-12);
  EXPECT_NEAR(ev(1).imag(), -2, 1e-12);
  EXPECT_NEAR(ev(2).imag(), 2, 1e-12);
  EXPECT_NEAR(ev(3).real(), 3, 1e-12);
}

TEST(Lti, ControllabilityRanks) {
  const StateSpace s = analytic_cartpole(ctms());
  EXPECT_EQ(controllability_rank(s.A, s.B), 4);
  EXPECT_EQ(controllability_rank(analytic_cartpole({}).A, analytic_cartpole({}).B), 4);
  EXPECT_EQ(controllability_rank(s.A, Eigen::MatrixXd::Zero(4, 1)), 0);
  // Nothing depends on the cart position, so an input acting on x alone never spreads: A e1 = 0.
  EXPECT_EQ(controllability_rank(s.A, Eigen::Vector4d(1, 0, 0, 0)), 1);
}

TEST(Lti, ObservabilityRanks) {
  const StateSpace s = analytic_cartpole(ctms());
  EXPECT_EQ(observability_rank(s.A, output_matrix({"x"})), 4);
  // Without the position the cart's integrator mode is invisible.
  EXPECT_EQ(observability_rank(s.A, output_matrix({"x_dot", "theta", "theta_dot"})), 3);
}
