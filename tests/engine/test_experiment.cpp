// Experiment: one object owns the scenario, plant, context and configured controllers; runs through it equal
// runs of fresh instances, in any order and in parallel.
#include <gtest/gtest.h>

#include "engine/work_pool.hpp"
#include "experiment.hpp"

using namespace ipbench;

namespace {

const std::string kImpulse = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";

void expect_same_run(const sim::RunResult& a, const sim::RunResult& b, const std::string& what) {
  ASSERT_EQ(a.rows, b.rows) << what;
  EXPECT_EQ(a.data, b.data) << what;  // bit for bit: same plant, noise samples and controller arithmetic
  EXPECT_EQ(a.failure, b.failure) << what;
}

}  // namespace

TEST(Experiment, ConfiguresEveryControllerOfTheScenarioInOrder) {
  sim::ScenarioOverrides o;
  o.controllers = {"pid", "lqr", "kfmpc"};
  const engine::Experiment ex = host::load_experiment(kImpulse, o);
  ASSERT_EQ(ex.size(), 3u);
  EXPECT_EQ(ex.controller(0).entry.name, "pid");
  EXPECT_EQ(ex.controller(1).entry.name, "lqr");
  EXPECT_EQ(ex.controller(2).entry.name, "kfmpc");
  EXPECT_EQ(ex.context().output_names, (std::vector<std::string>{"x", "theta"}));
  EXPECT_EQ(ex.context().control_period_s, ex.scenario().control_period_s);
  // The resolved scenario carries every controller's resolved block and its type.
  const YAML::Node resolved = ex.resolved_with_controllers();
  for (const char* name : {"pid", "lqr", "kfmpc"}) {
    ASSERT_TRUE(resolved["controllers"][name].IsMap()) << name;
    EXPECT_EQ(resolved["controllers"][name]["type"].as<std::string>(), name);
  }
}

TEST(Experiment, OutlivesMovesAndRunsInParallelAsInSequence) {
  sim::ScenarioOverrides o;
  o.preset = "ctms";
  o.controllers = {"lqr", "fsmc", "kfmpc", "fuzzy"};
  engine::Experiment moved = host::load_experiment(kImpulse, o);
  const plant::CartPoleModel* model_before = &moved.model();
  engine::Experiment ex = std::move(moved);  // references handed out before the move stay valid
  EXPECT_EQ(&ex.model(), model_before);
  std::vector<sim::RunResult> sequential;
  for (std::size_t i = 0; i < ex.size(); ++i) sequential.push_back(ex.run(i));
  const std::vector<sim::RunResult> parallel =
      engine::map_work<sim::RunResult>(ex.size(), [&](std::size_t i) { return ex.run(i); }, {.jobs = 4});
  for (std::size_t i = 0; i < ex.size(); ++i) expect_same_run(sequential[i], parallel[i], ex.controller(i).entry.name);
  // A fresh instance of the same entry runs identically (reset() really resets).
  for (std::size_t i = 0; i < ex.size(); ++i) {
    engine::ConfiguredController fresh = ex.configure(ex.scenario().controllers[i]);
    expect_same_run(sequential[i], ex.run(*fresh.controller), "fresh " + ex.controller(i).entry.name);
  }
}

TEST(Experiment, ABadBlockOrTypeFailsAtPreparationNamingTheKey) {
  sim::ScenarioOverrides o;
  o.controllers = {"lqr"};
  o.set = {"controllers.lqr.no_such_key=1"};
  try {
    (void)host::load_experiment(kImpulse, o);
    ADD_FAILURE() << "accepted an unknown controller key";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("controllers.lqr.no_such_key: unknown key"), std::string::npos) << m;
  }
  o.set = {};
  o.controllers = {"no_such_controller"};
  try {
    (void)host::load_experiment(kImpulse, o);
    ADD_FAILURE() << "accepted an unknown controller type";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("registered: lqr, pid"), std::string::npos) << e.what();
  }
}

TEST(Experiment, PlantOnlyConfiguresNothingAndRunsAnyController) {
  sim::ScenarioOverrides o;
  o.preset = "paper";
  const engine::Experiment ex = engine::Experiment::plant_only(sim::load_scenario(kImpulse, o));
  EXPECT_EQ(ex.size(), 0u);
  EXPECT_TRUE(ex.scenario().controllers.empty());
  engine::ZeroController zero;
  const sim::RunResult r = ex.run(zero);
  // The uncontrolled pole falls: the run ends at the theta limit, and says so with the values.
  EXPECT_EQ(r.failure, sim::FailureReason::theta_limit);
  EXPECT_NE(r.failure_detail.find("failure.max_abs_theta_rad"), std::string::npos) << r.failure_detail;
}

// --set KEY.N=VALUE (the dotted form `tunables:` uses) sets element N of a list, whether the scenario spells the list
// out or leaves it to the controller's defaults; a bad element is blamed on that --set.
TEST(Experiment, DottedSetOfAListElementEqualsSettingTheWholeList) {
  sim::ScenarioOverrides dotted, whole;
  dotted.controllers = whole.controllers = {"lqr"};
  dotted.set = {"controllers.lqr.Q.diag.2=500"};
  whole.set = {"controllers.lqr.Q={diag: [1000.0, 0.0, 500, 0.0]}"};
  engine::Experiment a = host::load_experiment(kImpulse, dotted), b = host::load_experiment(kImpulse, whole);
  // The resolved block echoes Q as the 4x4 matrix that was read.
  const YAML::Node qa = a.resolved_with_controllers()["controllers"]["lqr"]["Q"];
  ASSERT_TRUE(qa.IsSequence());
  ASSERT_EQ(qa.size(), 4u);
  EXPECT_EQ(qa[2][2].as<double>(), 500.0);
  EXPECT_EQ(qa[0][0].as<double>(), 1000.0);  // the other elements keep their defaults
  expect_same_run(a.run(0), b.run(0), "dotted --set against the whole list");
  // Where the list is spelled out by an earlier --set, the index descends into it.
  whole.set.push_back("controllers.lqr.Q.diag.3=7");
  const engine::Experiment c = host::load_experiment(kImpulse, whole);
  EXPECT_EQ(c.resolved_with_controllers()["controllers"]["lqr"]["Q"][3][3].as<double>(), 7.0);
  whole.set.back() = "controllers.lqr.Q.diag.9=7";
  try {
    (void)host::load_experiment(kImpulse, whole);
    ADD_FAILURE() << "accepted element 9 of a list of 4";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--set controllers.lqr.Q.diag.9: element 9 of a list of 4"), std::string::npos)
        << e.what();
  }
  dotted.set = {"controllers.lqr.Q.diag.1=-5"};
  try {
    (void)host::load_experiment(kImpulse, dotted);
    ADD_FAILURE() << "accepted a negative weight";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set controllers.lqr.Q.diag.1", 0), 0u) << e.what();
  }
}

namespace {

// Every numeric leaf of a controller's default block as a --set key (lists element by element: KEY.N), leaving out
// what is not the controller's own parameters (tunables:, by_preset:).
void numeric_keys(const YAML::Node& n, const std::string& path, std::vector<std::string>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (path.empty() && (k == "tunables" || k == "by_preset")) continue;
      numeric_keys(kv.second, path.empty() ? k : path + "." + k, out);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) numeric_keys(n[i], path + "." + std::to_string(i), out);
  } else if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    const bool yaml_non_finite = s == ".inf" || s == "-.inf" || s == "+.inf" || s == ".nan";
    if ((!s.empty() && end == s.c_str() + s.size()) || yaml_non_finite) out.push_back(path);
  }
}

}  // namespace

// .inf and .nan on every numeric key of every built-in's default block: refused before anything runs, naming the
// key (exit 2 on the command line), except the keys where infinity has a documented meaning; NaN everywhere.
TEST(ConfigHostile, EveryNumericKeyOfEveryBuiltinRefusesNonFiniteValues) {
  const std::set<std::string> infinity_means_none = {"kfmpc.constraints.u_max", "kfmpc.constraints.du_max_per_s"};
  std::set<std::string> accepted;
  std::size_t tried = 0;
  for (const auto& factory : host::controller_catalog({})) {
    std::vector<std::string> keys;
    numeric_keys(load_yaml_string(factory.default_yaml, factory.default_source), "", keys);
    EXPECT_FALSE(keys.empty()) << factory.name;
    for (const auto& key : keys) {
      for (const char* value : {".inf", "-.inf", ".nan"}) {
        sim::ScenarioOverrides o;
        o.controllers = {factory.name};
        const std::string set_key = "controllers." + factory.name + "." + key;
        o.set = {set_key + "=" + value};
        ++tried;
        try {
          (void)host::load_experiment(kImpulse, o);
          accepted.insert(factory.name + "." + key + (value[0] == '-' ? " -inf" : value[1] == 'n' ? " nan" : ""));
        } catch (const ConfigError& e) {
          const std::string msg = e.what();
          EXPECT_EQ(msg.rfind("--set " + set_key + ": expected ", 0), 0u) << msg;
          EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        }
      }
    }
  }
  EXPECT_GT(tried, 100u);
  EXPECT_EQ(accepted, infinity_means_none);
}

// The scenario keys where .inf means "none" keep taking it; the scenario's other numbers do not.
TEST(ConfigHostile, ScenarioKeysWhereInfinityMeansNoneTakeIt) {
  sim::ScenarioOverrides o;
  o.controllers = {"lqr"};
  o.set = {"control.u_max=.inf", "control.step_deadline_s=.inf", "control.run_deadline_s=.inf",
           "control.configure_deadline_s=.inf",
           "disturbances=[{type: sine, amplitude_N: 0.1, frequency_Hz: 1, end_s: .inf}, "
           "{type: stochastic, intensity_N2ps: 0.01, end_s: .inf}]"};
  EXPECT_NO_THROW((void)host::load_experiment(kImpulse, o));
  for (const char* set : {"control.u_max=.nan", "control.u_max=-.inf", "plant.cart_mass_kg=.inf",
                          "control.worker_memory_MiB=.inf", "duration_s=.inf",
                          "disturbances=[{type: pulse, start_s: 1, duration_s: .inf, amplitude_N: 1}]"}) {
    sim::ScenarioOverrides bad;
    bad.controllers = {"lqr"};
    bad.set = {set};
    EXPECT_THROW((void)host::load_experiment(kImpulse, bad), ConfigError) << set;
  }
}
