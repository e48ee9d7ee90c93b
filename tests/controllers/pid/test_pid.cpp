// The pid controller as configured from YAML: its discrete filters against the analytic continuous response,
// its reported state space against the closed loop of `linearize`, the anti-windup bounds, the tuning
// procedure behind its defaults, the acceptance scenario and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sys/wait.h>

#include "../baselines1_test_util.hpp"
#include "commands/commands.hpp"
#include "control/lti.hpp"
#include "controllers/pid/pid.hpp"

using namespace ipbench;
using ipbench::test::configure;
using ipbench::test::scalar;

namespace {

constexpr double kT = 0.01;  // the scenarios' control period

controllers::PidController& pid(const test::TestController& cc) {
  return dynamic_cast<controllers::PidController&>(*cc.controller);
}

double step(const test::TestController& cc, double x, double theta, double x_ref = 0.0) {
  const double y[2] = {x, theta};
  StepInput in;
  in.y = y;
  in.num_outputs = 2;
  in.x_ref_m = x_ref;
  double u = std::nan("");
  EXPECT_EQ(cc.controller->compute(in, u), StepStatus::ok);
  return u;
}

const char* kGains =
    "{cascade: %s, theta_loop: {kp: 40, ki: 25, kd: 3, derivative_filter_s: 0.05}, "
    "cart_loop: {kp: 0.06, kd: 0.2, derivative_filter_s: 0.3}, anti_windup: {method: %s, tracking_time_s: 0}}";

std::string gains_yaml(bool cascade, const std::string& aw = "back_calculation") {
  char buf[512];
  std::snprintf(buf, sizeof buf, kGains, cascade ? "true" : "false", aw.c_str());
  return buf;
}

}  // namespace

TEST(PidController, ThetaStepResponseIsTheContinuousPidWithFilteredDerivative) {
  // C(s) = -(kp + ki / s + kd s / (tf s + 1)) on theta. For a step theta0 applied at t = 0 the continuous
  // response is u(t) = -theta0 (kp + ki t + kd / tf e^{-t / tf}); held inputs make the ZOH form exact at samples.
  auto cc = configure("pid", "paper", gains_yaml(false));
  const double kp = 40, ki = 25, kd = 3, tf = 0.05, th0 = 0.01;
  step(cc, 0.0, 0.0);  // starts the filters at 0 (bumpless start at the first sample)
  for (int k = 0; k < 100; ++k) {
    const double t = k * kT;
    const double expected = -th0 * (kp + ki * t + kd / tf * std::exp(-t / tf));
    EXPECT_NEAR(step(cc, 0.0, th0), expected, 1e-9 * (1 + std::abs(expected))) << "k = " << k;
  }
}

TEST(PidController, CartStepResponseIsTheCascadeTransferFunction) {
  // theta_ref = kp_x x0 + kd_x x0 / tf_x e^{-t / tf_x}; u = kp theta_ref + ki int(theta_ref) (theta = 0, no D on theta
  // since theta is constant): int = kp_x x0 t + kd_x x0 (1 - e^{-t / tf_x}).
  auto cc = configure("pid", "ctms", gains_yaml(true));
  const double kp = 40, ki = 25, kpx = 0.06, kdx = 0.2, tfx = 0.3, x0 = 0.02;
  step(cc, 0.0, 0.0);
  for (int k = 0; k < 200; ++k) {
    const double t = k * kT;
    const double ref = kpx * x0 + kdx * x0 / tfx * std::exp(-t / tfx);
    const double integral = kpx * x0 * t + kdx * x0 * (1 - std::exp(-t / tfx));
    const double expected = kp * ref + ki * integral;
    EXPECT_NEAR(step(cc, x0, 0.0), expected, 1e-9 * (1 + std::abs(expected))) << "k = " << k;
  }
}

TEST(PidController, ReferenceEntersAsCartError) {
  auto a = configure("pid", "paper", gains_yaml(true));
  auto b = configure("pid", "paper", gains_yaml(true));
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(step(a, 0.3 + 0.01 * k, 0.001), step(b, 0.01 * k, 0.001, -0.3), 1e-12);
}

TEST(PidController, RunsExactlyTheDiscreteFormOfItsReportedStateSpace) {
  // What the tuner optimizes (ZOH of design_report's state_space) is what compute() runs: random inputs.
  auto cc = configure("pid", "ctms", gains_yaml(true));
  const control::StateSpace k = *cc.controller->design_report().state_space;
  ASSERT_EQ(k.A.rows(), 3);
  const control::DiscreteSystem d = control::zoh_discretize(k.A, k.B, kT);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.01);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(3);
  // The controller starts its filter states at the first sample; so does this reference.
  Eigen::Vector2d y(n(rng), n(rng));
  z(1) = y(1);
  z(2) = y(0);
  for (int i = 0; i < 300; ++i) {
    const double expected = (k.C * z + k.D * y)(0);
    EXPECT_NEAR(step(cc, y(0), y(1)), expected, 1e-9 * (1 + std::abs(expected))) << i;
    z = d.Ad * z + d.Bd * y;
    y << n(rng), n(rng);
  }
}

TEST(PidController, ClosedLoopOfLinearizeAndDesignJsonIsStable) {
  // The check, done as a user would: `ipbench linearize --json` (the MuJoCo and the analytic model)
  // closed with `ipbench design --json`'s state_space.
  for (const std::string preset : {"paper", "ctms"}) {
    std::ostringstream lin;
    sim::ScenarioOverrides o;
    o.preset = preset;
    ASSERT_EQ(commands::command_linearize("", o, true, lin), 0);
    const nlohmann::json L = nlohmann::json::parse(lin.str());
    std::ostringstream des;
    commands::RunOptions ro;
    ro.scenario_path = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";
    ro.overrides.preset = preset;
    ASSERT_EQ(commands::command_design(ro, "pid", true, des), 0);
    const nlohmann::json D = nlohmann::json::parse(des.str());
    ASSERT_FALSE(D["state_space"].is_null());
    auto mat = [](const nlohmann::json& j) {
      Eigen::MatrixXd m(j.size(), j.empty() ? 0 : j[0].size());
      for (size_t r = 0; r < j.size(); ++r)
        for (size_t c = 0; c < j[r].size(); ++c) m(r, c) = j[r][c].get<double>();
      return m;
    };
    control::StateSpace k{mat(D["state_space"]["A"]), mat(D["state_space"]["B"]), mat(D["state_space"]["C"]),
                          mat(D["state_space"]["D"])};
    EXPECT_EQ(D["state_space_input"], nlohmann::json({"x", "theta"}));
    for (const char* model : {"mujoco", "analytic"}) {
      control::StateSpace p{mat(L[model]["A"]), mat(L[model]["B"]), control::output_matrix({"x", "theta"}),
                            Eigen::MatrixXd::Zero(2, 1)};
      const Eigen::VectorXcd ev = control::sorted_eigenvalues(control::closed_loop_matrix(p, k));
      EXPECT_EQ(ev.size(), 7);
      EXPECT_LT(ev(ev.size() - 1).real(), -0.1) << preset << " " << model;
    }
    EXPECT_TRUE(D["warnings"].empty()) << D["warnings"].dump();
  }
}

TEST(PidController, ThetaOnlyLoopKeepsTheCartIntegrator) {
  auto cc = configure("pid", "paper", gains_yaml(false));
  const DesignReport r = cc.controller->design_report();
  ASSERT_TRUE(r.state_space);
  EXPECT_EQ(r.state_space->A.rows(), 2);                    // integral + theta filter, no cart filter
  EXPECT_EQ(r.state_space->B.col(0).norm(), 0.0);           // x is not fed back
  control::StateSpace p = cc.context.plant;
  p.C = cc.context.output_matrix;
  p.D = Eigen::MatrixXd::Zero(2, 1);
  const Eigen::VectorXcd ev = control::sorted_eigenvalues(control::closed_loop_matrix(p, *r.state_space));
  EXPECT_NEAR(ev(ev.size() - 1).real(), 0.0, 1e-9);  // the cart position mode stays at s = 0
  ASSERT_FALSE(r.warnings.empty());
}

TEST(PidController, BackCalculationHoldsTheIntegralAtItsSaturatedFixedPoint) {
  // Saturated with a constant error e: v' = ki e + (u_sat - u) / Tt, u = kp e + v (theta constant, no D),
  // so v -> u_sat + ki Tt e - kp e. Without anti-windup v grows like ki e t.
  const std::string extra = "control: {u_max: 0.5}";
  auto aw = configure("pid", "paper", gains_yaml(false), {}, extra);
  auto none = configure("pid", "paper", gains_yaml(false, "none"), {}, extra);
  const double kp = 40, ki = 25, kd = 3, th = -0.05, e = -th;  // u = kp e + ... wants +2 N > 0.5 N
  const double Tt = scalar(aw, "anti_windup_tracking_time_s");
  EXPECT_NEAR(Tt, std::sqrt(kd / ki), 1e-12);
  step(aw, 0, th);
  step(none, 0, th);
  for (int k = 0; k < 3000; ++k) {
    EXPECT_LE(std::abs(step(aw, 0, th)), 0.5 + 1e-12);
    step(none, 0, th);
  }
  const double v_star = 0.5 + ki * Tt * e - kp * e;
  EXPECT_NEAR(pid(aw).integral_action(), v_star, 1e-6);
  EXPECT_NEAR(pid(none).integral_action(), ki * e * 3001 * kT, 1e-6);
  // One second after the error vanishes the wound-up controller still pushes at the limit; the other does not.
  double u_aw = 0, u_none = 0;
  for (int k = 0; k < 100; ++k) {
    u_aw = step(aw, 0, 0.0);
    u_none = step(none, 0, 0.0);
  }
  EXPECT_LT(u_aw, 0.5 - 1e-3);
  EXPECT_DOUBLE_EQ(u_none, 0.5);
}

TEST(PidController, ClampingStopsIntegratingIntoTheLimit) {
  // PI on theta (no derivative kick): kp e = 2 N > 0.5 N saturates from the first sample on.
  auto cc = configure("pid", "paper",
                      "{cascade: false, theta_loop: {kp: 40, ki: 25, kd: 0, derivative_filter_s: 0.05}, "
                      "anti_windup: {method: clamping}}",
                      {}, "control: {u_max: 0.5}");
  for (int k = 0; k < 500; ++k) EXPECT_DOUBLE_EQ(step(cc, 0, -0.05), 0.5);
  EXPECT_EQ(pid(cc).integral_action(), 0.0);  // never integrated further into the limit
  // Unsaturated, it integrates again: v' = ki e.
  EXPECT_NEAR(step(cc, 0, 0.001), -0.04, 1e-12);
  EXPECT_NEAR(pid(cc).integral_action(), -25 * 0.001 * kT, 1e-12);
}

TEST(PidController, KeepsThetaWithinTheStableRangeThroughImpulse1N) {
  for (const std::string preset : {"paper", "ctms"}) ipbench::test::expect_impulse_acceptance("pid", preset);
}

TEST(PidController, BadGainBlocksAreConfigErrors) {
  const std::vector<std::string> bad = {
      "{theta_loop: {kp: -1}}",
      "{theta_loop: {kp: fast}}",
      "{theta_loop: {ki: -0.5}}",
      "{theta_loop: {derivative_filter_s: 0}}",
      "{theta_loop: {kp: 10, gain: 3}}",
      "{theta_loop: [1, 2, 3]}",
      "{cart_loop: {kd: -1}}",
      "{anti_windup: {method: magic}}",
      "{cascade: maybe}",
      "{extra: 1}",
  };
  for (const auto& b : bad) {
    try {
      configure("pid", "paper", b);
      ADD_FAILURE() << "accepted " << b;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("pid_test.yaml:"), std::string::npos) << what;  // names the file (and line)
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;             // one line
    }
  }
  // A cascade needs x among the measured outputs; the theta loop alone does not.
  EXPECT_THROW(configure("pid", "paper", "{}", {}, "sensors: {outputs: [theta]}"), ConfigError);
  EXPECT_NO_THROW(configure("pid", "paper", "{cascade: false}", {}, "sensors: {outputs: [theta]}"));
}

TEST(PidController, CommandLineExitsWith2AndOneLineOnABadGainBlock) {
  const std::string cmd = std::string(IPBENCH_BIN) + " run " + IPBENCH_SOURCE_DIR +
                          "/scenarios/impulse_1N.yaml --controller pid --out " + IPBENCH_TEST_TMP +
                          "/cli_out --set controllers.pid.theta_loop.kp=-3 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  const int status = p ? pclose(p) : -1;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_NE(out.find("--set controllers.pid.theta_loop.kp: expected a number > 0, got '-3'"), std::string::npos) << out;
}
