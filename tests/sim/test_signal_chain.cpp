// What sits between controller and plant (docs/plants.md "Between controller and plant"): input delay, its seeded
// jitter, the computation delay, per-output measurement delay and quantization. Each test checks one fact against
// an independent reference: a run without the chain, shifted; the true state the trace logged; the noise stream of
// the seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "engine/experiment.hpp"
#include "host/catalog.hpp"
#include "outputs/writers.hpp"
#include "sim/simulation.hpp"
#include "test_helpers.hpp"

using namespace ipbench;

namespace {

// At rest on the paper plant, no disturbance, every state measured, no noise; the pole may swing far (open loop).
const char* kOpenLoopYaml = R"(
name: chain
duration_s: 1.0
seed: 7
plant: {preset: paper}
sensors: {outputs: [x, x_dot, theta, theta_dot]}
failure: {max_abs_theta_rad: 3.0}
controllers: {lqr: {}}
)";

// An open-loop input program: a few steps of different amplitude by time (so y does not matter), or, with
// `ramp`, u = 1e-3 (k + 1) at tick k (increasing: the order of the applied samples shows in u). Logs what it sees.
class ProgramController final : public Controller {
 public:
  explicit ProgramController(bool ramp = false) : ramp_(ramp) {}
  void configure(ConfigBlock&, const ControllerContext&) override {}
  void reset() override {
    t_.clear();
    y_.clear();
    ticks_ = 0;
  }
  StepStatus compute(const StepInput& in, double& u_N) override {
    t_.push_back(in.t_s);
    y_.emplace_back(in.y, in.y + in.num_outputs);
    ++ticks_;
    if (ramp_) {
      u_N = 1e-3 * static_cast<double>(ticks_);
      return StepStatus::ok;
    }
    const double t = in.t_s;
    u_N = t < 0.05 ? 0.0 : t < 0.12 ? 0.6 : t < 0.2 ? -0.9 : t < 0.33 ? 0.35 : t < 0.4 ? -0.2 : 0.0;
    return StepStatus::ok;
  }
  DesignReport design_report() const override { return {}; }
  std::vector<double> t_;
  std::vector<std::vector<double>> y_;

 private:
  bool ramp_;
  int ticks_ = 0;
};

struct LoopRun {
  sim::RunResult result;
  std::vector<double> t;
  std::vector<std::vector<double>> y;
};

LoopRun run_with(const std::vector<std::string>& sets, bool ramp = false, const char* yaml = kOpenLoopYaml) {
  sim::ScenarioOverrides o;
  o.set = sets;
  const engine::Experiment ex = engine::Experiment::plant_only(test::scenario_from(yaml, o));
  ProgramController c(ramp);
  sim::ClosedLoop loop(ex.model(), ex.scenario(), c);
  LoopRun r;
  r.result = loop.run();
  r.t = c.t_;
  r.y = c.y_;
  return r;
}

double at(const sim::RunResult& r, std::size_t row, std::size_t col) { return r.data[row * r.columns.size() + col]; }

std::size_t column(const sim::RunResult& r, const std::string& name) {
  for (std::size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c] == name) return c;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// The true state of the delayed run at step k + shift equals the undelayed one at step k; before, it is at rest.
void expect_shifted(const sim::RunResult& plain, const sim::RunResult& delayed, std::size_t shift) {
  ASSERT_EQ(plain.failure, sim::FailureReason::none);
  ASSERT_EQ(delayed.failure, sim::FailureReason::none);
  ASSERT_EQ(plain.rows, delayed.rows);
  double largest = 0.0;
  for (std::size_t k = 0; k + shift < plain.rows; ++k)
    for (std::size_t c = 1; c <= 4; ++c) {
      ASSERT_NEAR(at(delayed, k + shift, c), at(plain, k, c), 1e-12) << "step " << k << " column " << plain.columns[c];
      largest = std::max(largest, std::abs(at(plain, k, c)));
    }
  EXPECT_GT(largest, 1e-3) << "the program moved the plant";
  for (std::size_t k = 0; k < shift; ++k)
    for (std::size_t c = 1; c <= 4; ++c) ASSERT_EQ(at(delayed, k, c), 0.0);
  // The trace's u is the input the plant got: the computed one, shifted; u_cmd keeps the computed one.
  const std::size_t u = column(delayed, "u"), u_cmd = column(delayed, "u_cmd");
  for (std::size_t k = 0; k + shift < plain.rows; ++k) {
    ASSERT_EQ(at(delayed, k + shift, u), at(plain, k, 5)) << "step " << k;
    ASSERT_EQ(at(delayed, k, u_cmd), at(plain, k, 5)) << "step " << k;
  }
}

}  // namespace

TEST(SignalChain, InputDelayShiftsTheOpenLoopResponseByWholeSteps) {
  const LoopRun plain = run_with({});
  EXPECT_EQ(plain.result.columns.back(), "x_ref") << "no u_cmd column without a delay";
  expect_shifted(plain.result, run_with({"control.input_delay_s=0.02"}).result, 20);
  expect_shifted(plain.result, run_with({"control.input_delay_s=0.007"}).result, 7);
}

TEST(SignalChain, ComputationDelayShiftsByOneControlPeriodAndAddsToTheInputDelay) {
  const LoopRun plain = run_with({});
  expect_shifted(plain.result, run_with({"control.computation_delay=true"}).result, 10);
  expect_shifted(plain.result, run_with({"control.computation_delay=true", "control.period_s=0.005"}).result, 5);
  expect_shifted(plain.result, run_with({"control.computation_delay=true", "control.input_delay_s=0.003"}).result, 13);
}

TEST(SignalChain, JitterIsSeededVariedAndNeverAppliesAnOlderSampleAfterANewerOne) {
  // Delays of 0 .. 25 steps at a 10-step period: a sample can arrive after the next one (it is then never applied).
  const std::vector<std::string> jitter = {"control.input_delay_s=0", "control.input_delay_max_s=0.025"};
  const LoopRun a = run_with(jitter, true), b = run_with(jitter, true);
  ASSERT_EQ(a.result.failure, sim::FailureReason::none) << a.result.failure_detail;
  EXPECT_EQ(a.result.data, b.result.data) << "one seed, one run";
  std::vector<std::string> other_seed = jitter;
  other_seed.push_back("seed=8");
  EXPECT_NE(run_with(other_seed, true).result.data, a.result.data) << "the jitter follows the seed";

  const std::size_t u = column(a.result, "u");
  std::set<std::size_t> delays;
  std::size_t overtaken = 0;
  double previous = 0.0;
  for (std::size_t k = 0; k < a.result.rows; ++k) {
    const double applied = at(a.result, k, u);
    ASSERT_GE(applied, previous) << "step " << k << ": an older sample after a newer one";
    previous = applied;
  }
  // Sample i (u = 1e-3 (i + 1), computed at step 10 i) first applied at step s: its delay is s - 10 i.
  const std::size_t ticks = a.result.rows / 10;
  for (std::size_t i = 0; i + 3 < ticks; ++i) {
    const double ui = 1e-3 * static_cast<double>(i + 1);
    std::size_t first = a.result.rows;
    for (std::size_t k = 10 * i; k < a.result.rows; ++k)
      if (at(a.result, k, u) == ui) {
        first = k;
        break;
      }
    if (first == a.result.rows) {
      ++overtaken;
      continue;
    }
    ASSERT_GE(first, 10 * i);
    ASSERT_LE(first - 10 * i, 25u) << "sample " << i;
    delays.insert(first - 10 * i);
  }
  EXPECT_GE(delays.size(), 10u) << "the delays vary";
  EXPECT_GT(overtaken, 0u) << "some samples were overtaken by newer ones";
  // Until the first sample arrives the plant gets 0.
  std::size_t first_arrival = 0;
  while (first_arrival < a.result.rows && at(a.result, first_arrival, u) == 0.0) ++first_arrival;
  ASSERT_LT(first_arrival, a.result.rows);
  EXPECT_LE(first_arrival, 25u);
  EXPECT_EQ(at(a.result, 0, column(a.result, "u_cmd")), 1e-3) << "computed at once";
}

TEST(SignalChain, JitterHasItsOwnStreamTheNoiseIsTheSeedsWithOrWithoutIt) {
  // u = 0 throughout (a controller that computes 0), so the plant rests at 0 and y is the noise alone.
  const char* yaml = R"(
name: noise
duration_s: 0.2
seed: 11
plant: {preset: paper}
sensors: {outputs: [x, theta], noise_std: {x: 0.001, theta: 0.002}}
metrics: {steady_window_s: 0.1}
controllers: {lqr: {}}
)";
  class Zero final : public Controller {
   public:
    void configure(ConfigBlock&, const ControllerContext&) override {}
    void reset() override { y.clear(); }
    StepStatus compute(const StepInput& in, double& u_N) override {
      y.insert(y.end(), in.y, in.y + in.num_outputs);
      u_N = 0.0;
      return StepStatus::ok;
    }
    DesignReport design_report() const override { return {}; }
    std::vector<double> y;
  };
  auto noise_seen = [&](const std::vector<std::string>& sets) {
    sim::ScenarioOverrides o;
    o.set = sets;
    const engine::Experiment ex = engine::Experiment::plant_only(test::scenario_from(yaml, o));
    Zero c;
    sim::ClosedLoop loop(ex.model(), ex.scenario(), c);
    loop.run();
    return c.y;
  };
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> expected;
  for (int tick = 0; tick < 20; ++tick) {
    expected.push_back(0.001 * normal(rng));
    expected.push_back(0.002 * normal(rng));
  }
  EXPECT_EQ(noise_seen({}), expected);
  EXPECT_EQ(noise_seen({"control.input_delay_s=0.001", "control.input_delay_max_s=0.03", "control.computation_delay=true"}),
            expected);
}

TEST(SignalChain, TheControllerSeesTheTrueStateOfTMinusTheMeasurementDelay) {
  const LoopRun r = run_with({"sensors.delay_s={x: 0.003, x_dot: 0, theta: 0.007, theta_dot: 0.025}"});
  ASSERT_EQ(r.result.failure, sim::FailureReason::none);
  const std::size_t delay[4] = {3, 0, 7, 25};
  ASSERT_EQ(r.t.size(), r.result.rows / 10);
  for (std::size_t tick = 0; tick < r.t.size(); ++tick) {
    const std::size_t n = tick * 10;
    ASSERT_DOUBLE_EQ(r.t[tick], at(r.result, n, 0));
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t source = n >= delay[i] ? n - delay[i] : 0;  // before t = delay: the initial state
      ASSERT_EQ(r.y[tick][i], at(r.result, source, 1 + i)) << "tick " << tick << " output " << r.result.columns[1 + i];
      ASSERT_EQ(r.y[tick][i], at(r.result, n, 7 + i)) << "the trace's y_ column is what the controller saw";
    }
  }
  EXPECT_NE(r.y.back()[2], at(r.result, (r.t.size() - 1) * 10, 3)) << "theta is seen late";
  EXPECT_EQ(r.result.columns.back(), "x_ref") << "a measurement delay adds no u_cmd column";
}

TEST(SignalChain, QuantizedMeasurementsAreWholeCountsOfTheResolutionAfterTheNoise) {
  const double q[4] = {0.001, 0.01, 2.0 * M_PI / 4096.0, 0.005};
  const std::string noise = "sensors.noise_std={x: 0.0004, x_dot: 0.003, theta: 0.001, theta_dot: 0.002}";
  const LoopRun plain = run_with({noise});
  char theta_q[64];
  std::snprintf(theta_q, sizeof theta_q, "%.17g", q[2]);
  const LoopRun r = run_with({noise, "sensors.resolution={x: 0.001, x_dot: 0.01, theta: " + std::string(theta_q) +
                                         ", theta_dot: 0.005}"});
  ASSERT_EQ(r.y.size(), plain.y.size());
  std::set<double> distinct;
  for (std::size_t tick = 0; tick < r.y.size(); ++tick)
    for (std::size_t i = 0; i < 4; ++i) {
      const double counts = r.y[tick][i] / q[i];
      ASSERT_LT(std::abs(counts - std::round(counts)), 1e-9) << "tick " << tick << " output " << i;
      // The same plant path and noise samples (open loop, one seed): the noisy value, rounded to the nearest count.
      ASSERT_EQ(r.y[tick][i], q[i] * std::round(plain.y[tick][i] / q[i])) << "tick " << tick << " output " << i;
      if (i == 0) distinct.insert(r.y[tick][i]);
    }
  EXPECT_GT(distinct.size(), 5u);
  // The metrics stay on the true state: the plant path is the unquantized run's.
  EXPECT_EQ(r.result.metrics.max_abs_theta_rad, plain.result.metrics.max_abs_theta_rad);
}

TEST(SignalChain, DelaysMustBeWholePhysicsStepsAndTheJitterRangeOrdered) {
  auto error_of = [](const std::vector<std::string>& sets) -> std::string {
    sim::ScenarioOverrides o;
    o.set = sets;
    try {
      test::scenario_from(kOpenLoopYaml, o);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of({"control.input_delay_s=0.0015"}).find("--set control.input_delay_s: expected a whole number of plant.timestep_s"),
            std::string::npos);
  EXPECT_NE(error_of({"control.input_delay_s=0.02", "control.input_delay_max_s=0.01"}).find("control.input_delay_max_s: expected at least"),
            std::string::npos);
  EXPECT_NE(error_of({"sensors.delay_s.theta=0.0005"}).find("sensors.delay_s.theta: expected a whole number"), std::string::npos);
  EXPECT_NE(error_of({"sensors.resolution.x=-1"}).find("sensors.resolution.x"), std::string::npos);
  EXPECT_EQ(error_of({"control.input_delay_s=0.02", "control.input_delay_max_s=0.05", "sensors.delay_s.theta=0.004"}), "");
  // Within 1e-9 of a whole step is one (0.003 / 0.001 is not exactly 3 in binary).
  EXPECT_EQ(error_of({"control.input_delay_s=0.003", "plant.timestep_s=0.0005"}), "");
}

TEST(SignalChain, ATwentyMillisecondInputDelayOnTheCtmsPlantWorsensLqrAndPid) {
  for (const std::string type : {"lqr", "pid"}) {
    auto run = [&](const std::vector<std::string>& sets) {
      sim::ScenarioOverrides o;
      o.preset = "ctms";
      o.controllers = {type};
      o.set = sets;
      engine::Experiment ex = host::prepare_experiment(
          sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o));
      const DesignReport report = engine::watched_design_report(*ex.controller(0).controller, ex.scenario());
      sim::ClosedLoop loop(ex.model(), ex.scenario(), *ex.controller(0).controller);
      return std::make_pair(loop.run(), report.warnings);
    };
    const auto [plain, plain_warnings] = run({});
    const auto [delayed, warnings] = run({"control.input_delay_s=0.02"});
    ASSERT_EQ(plain.failure, sim::FailureReason::none) << type;
    EXPECT_GT(delayed.metrics.max_abs_theta_rad, plain.metrics.max_abs_theta_rad) << type;
    std::printf("[ctms %s] peak theta %.6g rad without delay, %.6g rad with 20 ms input delay (%s)\n", type.c_str(),
                plain.metrics.max_abs_theta_rad, delayed.metrics.max_abs_theta_rad,
                delayed.failure == sim::FailureReason::none ? "ran to the end" : sim::failure_reason_name(delayed.failure));
    // Same columns and meaning, u_cmd appended.
    std::vector<std::string> columns = plain.columns;
    columns.push_back("u_cmd");
    EXPECT_EQ(delayed.columns, columns) << type;
    // The design report says the built-in design does not compensate it.
    for (const auto& w : plain_warnings) EXPECT_EQ(w.find("compensating"), std::string::npos) << w;
    bool said = false;
    for (const auto& w : warnings) said = said || w.find("designed without compensating the 20 ms input delay") != std::string::npos;
    EXPECT_TRUE(said) << type;
  }
}

TEST(SignalChain, TheContextTellsControllersTheChain) {
  sim::ScenarioOverrides o;
  o.set = {"control.input_delay_s=0.002", "control.input_delay_max_s=0.004", "control.computation_delay=true",
           "sensors.outputs=[x, theta]", "sensors.delay_s.theta=0.003", "sensors.resolution.x=0.0005"};
  const engine::Experiment ex = engine::Experiment::plant_only(test::scenario_from(kOpenLoopYaml, o));
  const ControllerContext& c = ex.context();
  EXPECT_EQ(c.input_delay_s, 0.002);
  EXPECT_EQ(c.input_delay_max_s, 0.004);
  EXPECT_TRUE(c.computation_delay);
  EXPECT_EQ(c.measurement_delay_s, (std::vector<double>{0.0, 0.003}));
  EXPECT_EQ(c.resolution, (std::vector<double>{0.0005, 0.0}));
  EXPECT_EQ(engine::uncompensated_delays(ex.scenario()),
            "designed without compensating the 2 ms to 4 ms (jittered) input delay, the one-period (10 ms) computation "
            "delay and the 3 ms measurement delay of theta (docs/plants.md)");
  const engine::Experiment plain = engine::Experiment::plant_only(test::scenario_from(kOpenLoopYaml));
  EXPECT_EQ(plain.context().input_delay_max_s, 0.0);
  EXPECT_FALSE(plain.context().computation_delay);
  EXPECT_EQ(engine::uncompensated_delays(plain.scenario()), "");
}

namespace {

// Returns the same u at every tick: a step of u from rest at t = 0.
class ConstantController final : public Controller {
 public:
  explicit ConstantController(double u) : u_(u) {}
  void configure(ConfigBlock&, const ControllerContext&) override {}
  void reset() override {}
  StepStatus compute(const StepInput&, double& u_N) override {
    u_N = u_;
    return StepStatus::ok;
  }
  DesignReport design_report() const override { return {}; }

 private:
  double u_;
};

// A short open-loop run of the constant controller with the sets, on the paper plant or the IP02 (volts).
sim::RunResult constant_run(double u, const std::vector<std::string>& sets, const char* preset = "paper") {
  sim::ScenarioOverrides o;
  o.set = sets;
  o.set.push_back("duration_s=0.3");
  o.set.push_back("metrics.steady_window_s=0.1");
  o.preset = preset;
  const engine::Experiment ex = engine::Experiment::plant_only(test::scenario_from(kOpenLoopYaml, o));
  ConstantController c(u);
  sim::ClosedLoop loop(ex.model(), ex.scenario(), c);
  return loop.run();
}

// Drives the scenario's plant directly (no ClosedLoop) with u_k at step k and returns the state after every step: an
// independent account of what the plant does under a given input sequence.
std::vector<std::array<double, 4>> drive_plant(const char* preset, const std::vector<double>& u) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  const engine::Experiment ex = engine::Experiment::plant_only(test::scenario_from(kOpenLoopYaml, o));
  plant::CartPoleData data(ex.model());
  data.reset({0, 0, 0, 0});
  std::vector<std::array<double, 4>> states;
  for (const double uk : u) {
    states.push_back(data.state());
    data.set_forces(uk, 0.0);
    EXPECT_TRUE(data.step());
  }
  return states;
}

}  // namespace

TEST(SignalChain, ActuatorLagTakesAStepOfUFromRestAsOneMinusExpOfMinusTOverTau) {
  // Force-driven (paper, N) and voltage-driven (ip02, V): the lag acts on u in its own unit either way. tau need not
  // be a whole number of physics steps.
  for (const char* preset : {"paper", "ip02"}) {
    for (const double tau : {0.02, 0.0137}) {
      const double u = 0.5;
      const sim::RunResult r = constant_run(u, {"control.actuator_lag_s=" + std::to_string(tau)}, preset);
      ASSERT_EQ(r.failure, sim::FailureReason::none) << preset << ": " << r.failure_detail;
      ASSERT_EQ(r.rows, 300u);
      const std::size_t cu = column(r, "u"), cmd = column(r, "u_cmd");
      EXPECT_EQ(r.columns.back(), "u_cmd") << "a lag alone adds the u_cmd column";
      std::vector<double> expected(r.rows);
      for (std::size_t k = 0; k < r.rows; ++k) {
        const double t = at(r, k, 0);
        expected[k] = u * (1.0 - std::exp(-t / tau));  // a' = (u - a) / tau, a(0) = 0
        ASSERT_NEAR(at(r, k, cu), expected[k], 1e-9) << preset << " tau " << tau << " step " << k;
        ASSERT_EQ(at(r, k, cmd), u) << "u_cmd is the computed u";
      }
      EXPECT_EQ(at(r, 0, cu), 0.0) << "u starts from rest";
      // The plant got exactly that u: MuJoCo driven directly with the analytic lag follows the same path.
      const auto states = drive_plant(preset, expected);
      for (std::size_t k = 0; k < r.rows; ++k)
        for (int i = 0; i < 4; ++i)
          ASSERT_NEAR(at(r, k, 1 + i), states[k][i], 1e-9) << preset << " step " << k << " state " << i;
      EXPECT_GT(std::abs(states.back()[0]), 1e-4) << "the input moved the cart";
      // The metrics' u is the applied (lagged) u, as it was the applied one before the lag.
      double peak = 0.0, energy = 0.0;
      for (const double v : expected) {
        peak = std::max(peak, std::abs(v));
        energy += v * v * 0.001;
      }
      EXPECT_NEAR(r.metrics.max_abs_u, peak, 1e-9);
      EXPECT_NEAR(r.metrics.control_energy, energy, 1e-9);
      EXPECT_NEAR(r.metrics.total_variation_u, expected.back(), 1e-9) << "a rises monotonically from 0";
      EXPECT_LT(r.metrics.max_abs_u, u);
    }
  }
}

TEST(SignalChain, ActuatorLagActsAfterSaturationAndTheInputDelay) {
  // 0.5 saturated at 0.3, 20 ms late: the plant gets 0.3 (1 - exp(-(t - 0.02) / tau)) from t = 0.02 s, 0 before.
  const double tau = 0.03, u_max = 0.3, delay = 0.02;
  const sim::RunResult r = constant_run(0.5, {"control.actuator_lag_s=0.03", "control.u_max=0.3", "control.input_delay_s=0.02"});
  ASSERT_EQ(r.failure, sim::FailureReason::none) << r.failure_detail;
  const std::size_t cu = column(r, "u");
  for (std::size_t k = 0; k < r.rows; ++k) {
    const double t = at(r, k, 0);
    const double expected = k < 20 ? 0.0 : u_max * (1.0 - std::exp(-(t - delay) / tau));
    ASSERT_NEAR(at(r, k, cu), expected, 1e-9) << "step " << k;
    ASSERT_EQ(at(r, k, column(r, "u_cmd")), u_max) << "u_cmd is saturated";
  }
}

TEST(SignalChain, ActuatorLagZeroIsBitIdenticalToNoKeyAndBadValuesAreRefused) {
  // The closed loop of the 1 N pulse with noise, LQR: metrics.json, trace and columns alike.
  auto run = [](const std::vector<std::string>& sets) {
    sim::ScenarioOverrides o;
    o.set = sets;
    o.controllers = {"lqr"};
    engine::Experiment ex = host::prepare_experiment(test::scenario_from(test::kImpulseYaml, o));
    sim::ClosedLoop loop(ex.model(), ex.scenario(), *ex.controller(0).controller);
    return loop.run();
  };
  const sim::RunResult plain = run({}), zero = run({"control.actuator_lag_s=0"});
  ASSERT_EQ(plain.failure, sim::FailureReason::none);
  EXPECT_EQ(outputs::metrics_json(zero).dump(), outputs::metrics_json(plain).dump());
  EXPECT_EQ(zero.columns, plain.columns);
  EXPECT_EQ(zero.data, plain.data);
  EXPECT_EQ(plain.columns.back(), "x_ref");
  // A lag changes the run (and the metrics of the applied u); the lagged loop still holds the pole.
  const sim::RunResult lagged = run({"control.actuator_lag_s=0.01"});
  EXPECT_EQ(lagged.failure, sim::FailureReason::none) << lagged.failure_detail;
  EXPECT_NE(lagged.metrics.max_abs_theta_rad, plain.metrics.max_abs_theta_rad);

  auto error_of = [](const std::string& set) -> std::string {
    sim::ScenarioOverrides o;
    o.set = {set};
    try {
      test::scenario_from(kOpenLoopYaml, o);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  for (const std::string bad : {"-0.01", ".inf", ".nan", "fast"})
    EXPECT_EQ(error_of("control.actuator_lag_s=" + bad).rfind("--set control.actuator_lag_s: expected", 0), 0u)
        << bad << ": " << error_of("control.actuator_lag_s=" + bad);
  EXPECT_EQ(error_of("control.actuator_lag_s=0.0005"), "") << "any time constant, not whole steps";
}

TEST(SignalChain, APulseTrainLeavesTheSensorNoiseOfTheSeed) {
  // The measured y minus the true state the trace logged is the noise: the same samples with a pulse train or without.
  auto noise = [](const std::vector<std::string>& sets) {
    sim::ScenarioOverrides o;
    o.set = sets;
    o.set.push_back("sensors.noise_std={x: 0.001, x_dot: 0.002, theta: 0.003, theta_dot: 0.004}");
    const LoopRun r = run_with(o.set);
    EXPECT_EQ(r.result.failure, sim::FailureReason::none) << r.result.failure_detail;
    std::vector<double> n;
    for (std::size_t tick = 0; tick < r.y.size(); ++tick)
      for (std::size_t i = 0; i < 4; ++i) n.push_back(r.y[tick][i] - at(r.result, 10 * tick, 1 + i));
    return std::make_pair(n, r.result);
  };
  const auto [plain, plain_run] = noise({});
  const auto [with_train, train_run] =
      noise({"disturbances=[{type: pulse_train, rate_per_s: 20, amplitude_N: 2, width_min_s: 0.01, width_max_s: 0.03}]"});
  ASSERT_EQ(plain.size(), with_train.size());
  for (std::size_t k = 0; k < plain.size(); ++k) ASSERT_NEAR(with_train[k], plain[k], 1e-12) << k;  // y - s rounds
  EXPECT_NE(train_run.data, plain_run.data) << "the train pushed the cart";
}
