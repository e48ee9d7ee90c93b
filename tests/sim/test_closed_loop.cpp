// The closed loop end to end on the MuJoCo plant: LQR holds the pole, failures are detected, noise is shared.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "experiment.hpp"
#include "test_helpers.hpp"

using namespace ipbench;
using ipbench::test::scenario_from;

namespace {

// A test double on the scenario's plant (the scenario's own controllers are not configured).
sim::RunResult run_with(const sim::Scenario& s, Controller& c) {
  return engine::Experiment::plant_only(s).run(c);
}

// The scenario prepared with only the built-in `name` (its block from the scenario when it lists one).
engine::Experiment prepare_named(const sim::Scenario& s, const std::string& name = "lqr") {
  sim::ControllerEntry e{name, name, YAML::Node()};
  for (const auto& c : s.controllers)
    if (c.name == name) e = c;
  sim::Scenario one = s;
  one.controllers = {e};
  return host::prepare_experiment(std::move(one));
}

sim::RunResult run_named(const sim::Scenario& s, const std::string& name = "lqr") { return prepare_named(s, name).run(0); }

// Test doubles for failure handling.
class ConstantController : public Controller {
 public:
  explicit ConstantController(double u) : u_(u) {}
  void configure(ConfigBlock&, const ControllerContext&) override {}
  void reset() override {}
  StepStatus compute(const StepInput&, double& u) override {
    u = u_;
    return StepStatus::ok;
  }
  DesignReport design_report() const override { return {}; }

 private:
  double u_;
};
class ThrowingController : public ConstantController {
 public:
  ThrowingController() : ConstantController(0) {}
  StepStatus compute(const StepInput& in, double&) override {
    if (in.t_s > 0.5) throw std::runtime_error("boom");
    return StepStatus::ok;
  }
};
// Records the measurements it is given, to compare noise between controllers.
class RecordingController : public ConstantController {
 public:
  RecordingController() : ConstantController(0) {}
  StepStatus compute(const StepInput& in, double& u) override {
    if (seen.size() < 200) seen.push_back(in.y[1]);
    u = 0;
    return StepStatus::ok;
  }
  std::vector<double> seen;
};

}  // namespace

class LqrImpulse : public ::testing::TestWithParam<std::string> {};

TEST_P(LqrImpulse, KeepsThePoleWithinTheStableRangeAndSettles) {
  sim::ScenarioOverrides o;
  o.preset = GetParam();
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml, o);
  const sim::RunResult r = run_named(s);
  EXPECT_EQ(r.failure, sim::FailureReason::none);
  EXPECT_LE(r.metrics.max_abs_theta_rad, 0.05);
  EXPECT_GT(r.metrics.max_abs_theta_rad, 1e-4);  // the pulse did something
  EXPECT_TRUE(r.metrics.settled);
  EXPECT_LT(r.metrics.settling_time_s, 4.0);
  EXPECT_EQ(r.rows, 6000u);
}
INSTANTIATE_TEST_SUITE_P(Presets, LqrImpulse, ::testing::Values("paper", "ctms"));

TEST(ClosedLoop, IdealFullStateLqrMatchesTheLinearPrediction) {
  // Small disturbance, no noise, ideal full state: the nonlinear plant stays close to the linear closed loop,
  // so the peak angle is within a few percent of the one predicted by integrating the linear model.
  sim::ScenarioOverrides o;
  o.set = {"sensors.noise_percent=0", "controllers.lqr.ideal_full_state=true", "control.period_s=0.001"};
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml, o);
  const sim::RunResult r = run_named(s);
  ASSERT_EQ(r.failure, sim::FailureReason::none);
  const engine::Experiment ex = prepare_named(s);
  const control::StateSpace lin = control::analytic_cartpole(ex.model().parameters());
  const Eigen::MatrixXd K = ex.controller(0).controller->design_report().gains[0].second;
  const Eigen::MatrixXd Acl = lin.A - lin.B * K;
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  double peak = 0;
  const double dt = 1e-4;
  for (int k = 0; k < 60000; ++k) {
    const double t = k * dt;
    const double F = (t >= 1.0 && t < 1.1) ? 1.0 : 0.0;
    // RK4 on the linear closed loop.
    auto f = [&](const Eigen::Vector4d& z) { return Eigen::Vector4d(Acl * z + lin.B * F); };
    const Eigen::Vector4d k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    peak = std::max(peak, std::abs(x(2)));
  }
  EXPECT_NEAR(r.metrics.max_abs_theta_rad, peak, 0.03 * peak);
}

TEST(ClosedLoop, OpenLoopPoleFallsAndIsReported) {
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml);
  ConstantController zero(0.0);
  const sim::RunResult r = run_with(s, zero);
  EXPECT_EQ(r.failure, sim::FailureReason::theta_limit);
  EXPECT_GT(r.failure_time_s, 1.0);  // falls after the pulse
  EXPECT_LT(r.rows, 6000u);
}

TEST(ClosedLoop, NanAndExceptionFromControllerEndTheRunWithAReason) {
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml);
  ConstantController nan(std::nan(""));
  EXPECT_EQ(run_with(s, nan).failure, sim::FailureReason::controller_nan);
  ThrowingController thrower;
  const sim::RunResult r = run_with(s, thrower);
  EXPECT_EQ(r.failure, sim::FailureReason::controller_exception);
  EXPECT_NEAR(r.failure_time_s, 0.51, 0.011);
  // failure_detail says why, with the value or the message.
  EXPECT_EQ(r.failure_detail, "compute() threw: boom");
  EXPECT_EQ(run_with(s, nan).failure_detail, "compute() returned u = nan");
  ConstantController inf(std::numeric_limits<double>::infinity());
  EXPECT_EQ(run_with(s, inf).failure_detail, "compute() returned u = inf");
}

TEST(ClosedLoop, CartAtTheRailEndFails) {
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml);
  ConstantController push(50.0);
  const sim::RunResult r = run_with(s, push);
  EXPECT_EQ(r.failure, sim::FailureReason::rail_end);
  EXPECT_NE(r.failure_detail.find("reached the rail end"), std::string::npos) << r.failure_detail;
  // A run that does not fail has no detail.
  EXPECT_EQ(run_named(s).failure_detail, "");
}

TEST(ClosedLoop, SaturationLimitsTheAppliedForce) {
  sim::ScenarioOverrides o;
  o.set = {"control.u_max=2.0"};
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml, o);
  ConstantController push(5.0);
  const sim::RunResult r = run_with(s, push);
  EXPECT_NEAR(r.metrics.max_abs_u, 2.0, 1e-12);
}

TEST(ClosedLoop, EveryControllerSeesTheSameNoiseAndRunsAreRepeatable) {
  const sim::Scenario s = scenario_from(ipbench::test::kImpulseYaml);
  RecordingController a, b;
  run_with(s, a);
  run_with(s, b);
  ASSERT_EQ(a.seen.size(), 200u);
  EXPECT_EQ(a.seen, b.seen);
  // The measured theta noise has the configured std (1 % of 0.05 rad) while the true theta is ~0 before the pulse.
  double sq = 0;
  for (int i = 0; i < 100; ++i) sq += a.seen[i] * a.seen[i];
  EXPECT_NEAR(std::sqrt(sq / 100), 5e-4, 1.5e-4);
  const sim::RunResult r1 = run_named(s), r2 = run_named(s);
  EXPECT_EQ(r1.data, r2.data);
}

TEST(ClosedLoop, ForeignMjcfRunsWithLqrFromItsNumericLinearization) {
  const std::string yaml = std::string(R"(
name: other
duration_s: 6
plant:
  model: )") + IPBENCH_SOURCE_DIR + R"(/tests/plant/data/other_cartpole.xml
  slide_joint: rail
  hinge_joint: pivot
  hinge_sign: -1
sensors: {noise_percent: 1}
disturbances: [{type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}]
controllers: {lqr: {}}
)";
  const sim::Scenario s = scenario_from(yaml);
  EXPECT_EQ(s.design_model, "mujoco");
  EXPECT_EQ(s.preset, "none");
  const sim::RunResult r = run_named(s);
  EXPECT_EQ(r.failure, sim::FailureReason::none);
  EXPECT_LE(r.metrics.max_abs_theta_rad, 0.05);
  EXPECT_TRUE(r.metrics.settled);
}
