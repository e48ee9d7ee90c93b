// The lqr controller as configured from YAML: its gain against published and independent values, its
// estimator against the continuous design, and its errors.
#include <gtest/gtest.h>

#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "experiment.hpp"
#include "commands/commands.hpp"

using namespace ipbench;

namespace {

test::TestController configure(const std::string& preset, const std::string& block_yaml,
                               std::vector<std::string> sets = {}) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  o.set = std::move(sets);
  return test::first_controller(
      test::prepare_yaml("name: t\nplant: {preset: paper}\ncontrollers:\n  lqr: " + block_yaml + "\n", "lqr_test.yaml", o));
}

Eigen::MatrixXd gain(const test::TestController& cc, const std::string& name) {
  for (const auto& [n, m] : cc.controller->design_report().gains)
    if (n == name) return m;
  ADD_FAILURE() << "no gain " << name;
  return {};
}

}  // namespace

TEST(LqrController, CtmsGainMatchesThePublishedTutorialValue) {
  // University of Michigan CTMS, inverted pendulum state-space design: Q = diag(1,0,1,0), R = 1 gives
  // K = [-1.0000 -1.6567 18.6854 3.4594] (their sign convention for theta matches ours here).
  const auto cc = configure("ctms", "{Q: {diag: [1, 0, 1, 0]}, R: 1}");
  const Eigen::RowVector4d expected(-1.0, -1.6567, 18.6854, 3.4594);
  const Eigen::MatrixXd K = gain(cc, "K");
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(K(0, i), expected(i), 1e-4) << i;
}

TEST(LqrController, GainSolvesTheRiccatiEquationOfTheDesignModel) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto cc = configure(preset, "{}");
    const control::StateSpace& p = cc.context.plant;
    const Eigen::MatrixXd Q = gain(cc, "Q"), R = gain(cc, "R"), K = gain(cc, "K");
    // Independent check: the closed loop A - B K is stable and K = R^-1 B^T X with X from the Hamiltonian.
    Eigen::MatrixXd H(8, 8);
    H << p.A, -p.B * R.inverse() * p.B.transpose(), -Q, -p.A.transpose();
    Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(H);
    Eigen::MatrixXcd U(8, 4);
    int k = 0;
    for (int i = 0; i < 8; ++i)
      if (es.eigenvalues()(i).real() < 0) U.col(k++) = es.eigenvectors().col(i);
    ASSERT_EQ(k, 4);
    const Eigen::MatrixXd X = (U.bottomRows(4) * U.topRows(4).inverse()).real();
    const Eigen::MatrixXd K_indep = R.inverse() * p.B.transpose() * X;
    EXPECT_LT((K - K_indep).norm() / K_indep.norm(), 1e-6) << preset;
  }
}

TEST(LqrController, EstimatorIsTheKalmanFilterOfTheMeasuredOutputs) {
  const auto cc = configure("paper", "{}");
  const Eigen::MatrixXd L = gain(cc, "L");
  ASSERT_EQ(L.rows(), 4);
  ASSERT_EQ(L.cols(), 2);
  const control::KalmanDesign kf = control::design_kalman(cc.context.plant.A, cc.context.plant.B, cc.context.output_matrix,
                                                          gain(cc, "process_noise"), gain(cc, "measurement_noise"));
  EXPECT_LT((L - kf.L).norm(), 1e-9 * kf.L.norm());
  const auto report = cc.controller->design_report();
  ASSERT_TRUE(report.state_space);
  // Separation principle: closed-loop poles = regulator poles + estimator poles.
  const control::StateSpace plant = control::measured_plant(cc.context.plant, cc.context.output_matrix);
  const Eigen::VectorXcd cl = control::sorted_eigenvalues(control::closed_loop_matrix(plant, *report.state_space));
  Eigen::MatrixXd both = Eigen::MatrixXd::Zero(8, 8);
  both.topLeftCorner(4, 4) = plant.A - plant.B * gain(cc, "K");
  both.bottomRightCorner(4, 4) = plant.A - L * plant.C;
  const Eigen::VectorXcd sep = control::sorted_eigenvalues(both);
  for (int i = 0; i < 8; ++i) EXPECT_LT(std::abs(cl(i) - sep(i)), 1e-6 * (1 + std::abs(sep(i))));
}

TEST(LqrController, DefaultsAreEchoedAndBadBlocksRejected) {
  const auto cc = configure("paper", "{}");
  EXPECT_DOUBLE_EQ(cc.resolved_block["R"].as<double>(), 1.0);
  EXPECT_DOUBLE_EQ(cc.resolved_block["estimator"]["process_noise"].as<double>(), 1.0);
  EXPECT_THROW(configure("paper", "{R: 0}"), ConfigError);
  EXPECT_THROW(configure("paper", "{Q: {diag: [1, 0, -1, 0]}}"), ConfigError);
  EXPECT_THROW(configure("paper", "{estimator: {measurement_noise: [1, 2, 3]}}"), ConfigError);
  EXPECT_THROW(configure("paper", "{extra: 1}"), ConfigError);
  // An undetectable weight (nothing weighted) has no stabilizing solution: a design error reported as bad input.
  EXPECT_THROW(configure("paper", "{Q: {diag: [0, 0, 0, 0]}, R: 1}"), ConfigError);
}

TEST(LqrController, PresetSectionOfDefaultsIsMerged) {
  ControllerFactory f;
  f.default_source = "x/default.yaml";
  f.default_yaml = "R: 1\nestimator: {a: 1, b: 2}\nby_preset:\n  ctms: {R: 5, estimator: {b: 3}}\n";
  const YAML::Node ctms = engine::controller_defaults(f, "ctms");
  EXPECT_EQ(ctms["R"].as<double>(), 5.0);
  EXPECT_EQ(ctms["estimator"]["a"].as<double>(), 1.0);
  EXPECT_EQ(ctms["estimator"]["b"].as<double>(), 3.0);
  EXPECT_FALSE(ctms["by_preset"]);
  EXPECT_EQ(engine::controller_defaults(f, "paper")["R"].as<double>(), 1.0);
}
