// One controller interface: capabilities declared up front (the true state reaches only the controllers that
// read it), the n-state design context checked by the built-ins written for the cart-pole, and design reports in
// a time base (a discrete controller's loop is closed with the plant under a zero-order hold, poles in the z plane).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <memory>
#include <string>

#include "control/lti.hpp"
#include "controllers/registry.hpp"
#include "engine/experiment.hpp"
#include "experiment.hpp"
#include "sim/simulation.hpp"

using namespace ipbench;

namespace {

const std::string kImpulse = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";

ConfigBlock default_block(const ControllerFactory& f, const std::string& preset) {
  auto defaults_source = std::make_shared<ConfigSource>();
  defaults_source->file = f.default_source;
  YAML::Node user(YAML::NodeType::Map);
  user["type"] = f.name;
  ConfigBlock b(user, std::make_shared<ConfigSource>(), "controllers." + f.name, engine::controller_defaults(f, preset),
                defaults_source);
  b.get_string("type", f.name);
  return b;
}

// Records what compute() was handed.
class Spy final : public Controller {
 public:
  explicit Spy(bool reads) : reads_(reads) {}
  void configure(ConfigBlock&, const ControllerContext&) override {}
  void reset() override { saw_state_ = saw_null_ = 0; }
  StepStatus compute(const StepInput& in, double& u) override {
    (in.true_state ? saw_state_ : saw_null_) += 1;
    u = 0.0;
    return StepStatus::ok;
  }
  DesignReport design_report() const override { return {}; }
  bool reads_true_state() const override { return reads_; }
  int saw_state_ = 0, saw_null_ = 0;

 private:
  bool reads_;
};

}  // namespace

TEST(ApiInterface, OnlyTheBuiltinsWithAnIdealFullStateModeDeclareTheTrueState) {
  for (const auto& f : builtin_controllers())
    EXPECT_EQ(f.capabilities.reads_true_state, f.name == "lqr" || f.name == "kfmpc") << f.name;
}

TEST(ApiInterface, TheRunnerHandsTheTrueStateOnlyToAControllerThatReadsIt) {
  const auto ex = test::prepare_file(kImpulse);
  for (const bool reads : {false, true}) {
    Spy spy(reads);
    sim::ClosedLoop loop(ex->model(), ex->scenario(), spy);
    loop.run();
    EXPECT_GT(spy.saw_state_ + spy.saw_null_, 50);
    EXPECT_EQ(spy.saw_state_, reads ? spy.saw_state_ + spy.saw_null_ : 0) << reads;
  }
}

TEST(ApiInterface, LqrReadsTheTrueStateOnlyWhenConfiguredIdealFullState) {
  sim::ScenarioOverrides o;
  o.controllers = {"lqr"};
  EXPECT_FALSE(test::prepare_file(kImpulse, o)->controller(0).controller->reads_true_state());
  o.set = {"controllers.lqr.ideal_full_state=true"};
  const auto ex = test::prepare_file(kImpulse, o);
  EXPECT_TRUE(ex->controller(0).controller->reads_true_state());
  EXPECT_TRUE(engine::watched_design_report(*ex->controller(0).controller, ex->scenario()).reads_true_state);
  const sim::RunResult r = ex->run(0);
  EXPECT_EQ(r.failure, sim::FailureReason::none);  // it got the state (without it compute() fails)
}

TEST(ApiInterface, TheContextNamesTheCartPoleStates) {
  const auto ex = test::prepare_file(kImpulse);
  EXPECT_EQ(ex->context().state_names, (std::vector<std::string>{"x", "x_dot", "theta", "theta_dot"}));
}

TEST(ApiInterface, EveryBuiltinRefusesADesignModelThatIsNotTheFourStateCartPole) {
  const auto ex = test::prepare_file(kImpulse);
  ControllerContext ctx = ex->context();
  const int n = 5;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.topLeftCorner(4, 4) = ctx.plant.A;
  A(4, 4) = -1.0;
  ctx.plant.A = A;
  ctx.plant.B = Eigen::MatrixXd::Zero(n, 1);
  ctx.plant.B.topRows(4) = ex->context().plant.B;
  ctx.plant.C = Eigen::MatrixXd::Identity(n, n);
  ctx.plant.D = Eigen::MatrixXd::Zero(n, 1);
  ctx.state_names.push_back("actuator_lag");
  ctx.output_matrix.conservativeResize(Eigen::NoChange, n);
  ctx.output_matrix.col(4).setZero();
  for (const auto& f : builtin_controllers()) {
    ConfigBlock block = default_block(f, ctx.preset);
    ControllerPtr c = f.create();
    try {
      c->configure(block, ctx);
      ADD_FAILURE() << f.name << " accepted a 5-state model";
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("needs the 4-state cart-pole design model"), std::string::npos) << f.name << ": " << m;
      EXPECT_NE(m.find("has 5 states (x, x_dot, theta, theta_dot, actuator_lag)"), std::string::npos) << m;
    }
  }
}

TEST(ApiInterface, ADiscreteLqrLoopIsClosedInTheZPlaneAndIsStable) {
  const auto ex = test::prepare_file(kImpulse);
  const ControllerContext& ctx = ex->context();
  const double T = ctx.control_period_s;
  // A discrete LQR from the true state at the control period: the plant under a zero-order hold, the discrete
  // Riccati equation iterated to its fixed point.
  const control::DiscreteSystem d = control::zoh_discretize(ctx.plant.A, ctx.plant.B, T);
  const Eigen::Matrix4d Q = Eigen::Vector4d(1000.0, 0.0, 1000.0, 0.0).asDiagonal();
  const double R = 1.0;
  Eigen::MatrixXd P = Q;
  Eigen::MatrixXd K;
  for (int i = 0; i < 200000; ++i) {
    K = d.Bd.transpose() * P * d.Ad / (R + (d.Bd.transpose() * P * d.Bd)(0, 0));
    const Eigen::MatrixXd next = Q + d.Ad.transpose() * P * (d.Ad - d.Bd * K);
    if ((next - P).norm() <= 1e-10 * P.norm()) break;
    P = 0.5 * (next + next.transpose());
  }
  DesignReport r;
  r.reads_true_state = true;
  control::StateSpace k;
  k.A = Eigen::MatrixXd::Zero(0, 0);
  k.B = Eigen::MatrixXd::Zero(0, 4);
  k.C = Eigen::MatrixXd::Zero(1, 0);
  k.D = -K;
  r.state_space = k;
  r.time_base = TimeBase::sampled(T);
  const engine::LoopPoles loop = engine::closed_loop_poles(ctx, r);
  ASSERT_EQ(loop.poles.size(), 4);
  EXPECT_TRUE(loop.stable);
  EXPECT_LT(loop.stability_measure, 1.0);
  for (Eigen::Index i = 0; i < loop.poles.size(); ++i) {
    EXPECT_LT(std::abs(loop.poles(i)), 1.0) << loop.poles(i);
    EXPECT_LT(loop.continuous_poles(i).real(), 0.0);
    // ln(z) / T maps back onto z.
    EXPECT_NEAR(std::abs(std::exp(loop.continuous_poles(i) * T) - loop.poles(i)), 0.0, 1e-12);
  }
  // They are the eigenvalues of Ad - Bd K, the discrete LQR's own closed loop.
  const Eigen::VectorXcd direct = control::sorted_eigenvalues(d.Ad - d.Bd * K);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(std::abs(direct(i) - loop.poles(i)), 0.0, 1e-9);
  // A discrete period that is not positive is refused.
  r.time_base.period_s = 0.0;
  EXPECT_THROW(engine::closed_loop_poles(ctx, r), ConfigError);
}

TEST(ApiInterface, AContinuousReportKeepsItsSPlanePoles) {
  sim::ScenarioOverrides o;
  o.controllers = {"lqr"};
  o.set = {"controllers.lqr.ideal_full_state=true"};
  const auto ex = test::prepare_file(kImpulse, o);
  const DesignReport r = engine::watched_design_report(*ex->controller(0).controller, ex->scenario());
  const engine::LoopPoles loop = engine::closed_loop_poles(ex->context(), r);
  EXPECT_FALSE(loop.time_base.discrete);
  EXPECT_TRUE(loop.stable);
  // u = -K x from the true state: the poles of A - B K.
  const Eigen::MatrixXd K = -r.state_space->D;
  const Eigen::VectorXcd direct = control::sorted_eigenvalues(ex->context().plant.A - ex->context().plant.B * K);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(std::abs(direct(i) - loop.poles(i)), 0.0, 1e-9);
}
