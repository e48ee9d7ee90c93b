// The command-line contract, exercised through the real binary.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "run_binary.hpp"

namespace fs = std::filesystem;

namespace {

using Result = ipbench::test::CommandResult;
using ipbench::test::read_json;
using ipbench::test::write_file;

Result run(const std::string& args) { return ipbench::test::run_ipbench(args); }
using ipbench::test::tmp_dir;

std::string scenario(const std::string& name) { return std::string(IPBENCH_SOURCE_DIR) + "/scenarios/" + name; }

// `ipbench run` on each scenario text: exit 2, one line naming the file and holding the expected text (right
// after the file name when `after_file`), no output folder.
void expect_bad_scenarios(const fs::path& dir, const std::vector<std::pair<std::string, std::string>>& cases,
                          bool after_file) {
  int i = 0;
  for (const auto& [yaml, expected] : cases) {
    const std::string file = write_file(dir / ("case" + std::to_string(i++) + ".yaml"), yaml);
    const fs::path out = dir / "out";
    const Result r = run("run " + file + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << yaml << r.out;
    const std::string want = after_file ? file + expected : expected;
    EXPECT_NE(r.out.find(want), std::string::npos) << "expected '" << want << "' in: " << r.out;
    EXPECT_NE(r.out.find(file), std::string::npos) << r.out;  // names the file
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;  // one line
    EXPECT_FALSE(fs::exists(out)) << "partial output for: " << yaml;
  }
}

}  // namespace

TEST(Cli, ListShowsBuiltins) {
  const Result r = run("list");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("lqr\n"), std::string::npos);
}

TEST(Cli, RunWritesMetricsTraceAndResolvedScenario) {
  const fs::path out = tmp_dir("run_impulse");
  for (const std::string preset : {"paper", "ctms"}) {
    const Result r = run("run " + scenario("impulse_1N.yaml") + " --preset " + preset + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json m = read_json(out / "metrics.json");
    EXPECT_EQ(m["scenario"], "impulse_1N");
    EXPECT_EQ(m["preset"], preset);
    const auto& lqr = m["controllers"]["lqr"];
    for (const char* key : {"settling_time_s", "overshoot_rad", "undershoot_rad", "steady_state_error_rad",
                            "max_abs_theta_rad", "max_abs_x_m", "max_abs_u", "control_energy", "failed",
                            "failure_reason"})
      EXPECT_TRUE(lqr.contains(key)) << key;
    EXPECT_FALSE(lqr["failed"].get<bool>());
    EXPECT_LE(lqr["max_abs_theta_rad"].get<double>(), 0.05);
    EXPECT_FALSE(lqr.contains("step_cost_ns"));  // wall time lives in timing.csv, so metrics.json is reproducible
    {
      std::ifstream timing(out / "timing.csv");
      std::string head, row;
      std::getline(timing, head);
      std::getline(timing, row);
      EXPECT_EQ(head, "controller,step_cost_ns_median");
      ASSERT_EQ(row.rfind("lqr,", 0), 0u) << row;
      EXPECT_GT(std::stod(row.substr(4)), 0.0) << row;
    }
    std::ifstream trace(out / "lqr" / "trace.csv");
    std::string header;
    std::getline(trace, header);
    EXPECT_EQ(header.rfind("t,x,x_dot,theta,theta_dot,u,F,y_x,y_theta", 0), 0u) << header;
    std::string line;
    int rows = 0;
    while (std::getline(trace, line)) ++rows;
    EXPECT_EQ(rows, 600);  // 6 s at the 0.01 s trace period
    EXPECT_TRUE(fs::exists(out / "resolved_scenario.yaml"));
    std::ifstream resolved(out / "resolved_scenario.yaml");
    std::stringstream text;
    text << resolved.rdbuf();
    EXPECT_NE(text.str().find("process_noise"), std::string::npos);  // controller defaults are echoed
  }
}

TEST(Cli, LinearizeAnalyticMatchesMujoco) {
  for (const std::string preset : {"paper", "ctms"}) {
    const Result r = run("linearize --json --preset " + preset);
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    double diff = 0, norm = 0;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k) {
        const double a = j["analytic"]["A"][i][k], b = j["mujoco"]["A"][i][k];
        diff += (a - b) * (a - b);
        norm += a * a;
      }
    EXPECT_LT(std::sqrt(diff / norm), 1e-3) << preset;
    // Notes: psi = (M+m)(I+ml^2)-(ml)^2 with M=.5, m=.2, l=.3, b=.1, g=9.8.
    const double I = preset == "paper" ? 0.3 : 0.006, M = 0.5, m = 0.2, l = 0.3;
    const double psi = (M + m) * (I + m * l * l) - (m * l) * (m * l);
    EXPECT_NEAR(j["analytic"]["A"][3][2].get<double>(), m * 9.8 * l * (M + m) / psi, 1e-12);
    EXPECT_NEAR(j["analytic"]["B"][1][0].get<double>(), (I + m * l * l) / psi, 1e-12);
  }
}

TEST(Cli, DesignReportsLqrGainWeightsAndStableClosedLoop) {
  const Result r = run("design " + scenario("impulse_1N.yaml") + " --controller lqr --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["gains"]["K"].size(), 1u);
  EXPECT_EQ(j["gains"]["K"][0].size(), 4u);
  EXPECT_EQ(j["gains"]["Q"].size(), 4u);
  EXPECT_EQ(j["gains"]["R"][0][0].get<double>(), 1.0);
  EXPECT_EQ(j["state_space"]["B"][0].size(), 2u);  // from the two measured outputs
  EXPECT_EQ(j["closed_loop_poles"].size(), 8u);    // plant 4 + estimator 4
  for (const auto& p : j["closed_loop_poles"]) EXPECT_LT(p[0].get<double>(), 0.0);
}

TEST(Cli, BadInputExitsTwoWithOneLineAndWritesNothing) {
  const fs::path dir = tmp_dir("bad_inputs");
  const std::string good = "name: bad\nplant: {preset: paper}\ncontrollers: {lqr: {}}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name: bad\nplant: {pole_mass_kg: heavy}\ncontrollers: {lqr: {}}\n", ":2: plant.pole_mass_kg: expected a number"},
      {"name: bad\nplant: {preset: paper}\ncolour: red\ncontrollers: {lqr: {}}\n", ":3: colour: unknown key"},
      {"name: bad\ncontrollers:\n  lqr: {R: -1}\n", ":3: controllers.lqr.R: expected a number > 0"},
      {"name: bad\ncontrollers:\n  lqr: {Q: [[1, 2]]}\n", "controllers.lqr.Q: expected a 4x4 matrix"},
      {"name: bad\ncontrollers:\n  lqr: {typo: 1}\n", "controllers.lqr.typo: unknown key"},
      {"name: bad\ncontrollers: {nosuch: {}}\n", "unknown controller type 'nosuch'"},
      {"name: bad\nplant: {model: missing.xml}\ncontrollers: {lqr: {}}\n", "plant.model: expected"},
      {"name: bad\nplant: {slide_joint: nope}\ncontrollers: {lqr: {}}\n", "no slide joint named 'nope'"},
      {"name: bad\nduration_s: [1, 2]\ncontrollers: {lqr: {}}\n", ":2: duration_s: expected a number"},
      {"name: bad\nplant: {preset: paper\n", "YAML syntax error"},
      {"name: bad\nplugins: [nothere.so]\ncontrollers: {lqr: {}}\n", "nothere.so: plugin file not found"},
  };
  expect_bad_scenarios(dir, cases, false);
  EXPECT_EQ(run("run " + write_file(dir / "ok.yaml", good) + " --out " + (dir / "ok").string()).code, 0);
  EXPECT_EQ(run("run /nonexistent.yaml").code, 2);
  EXPECT_EQ(run("run " + scenario("impulse_1N.yaml") + " --set plant.pole_mass_kg=-1 --out " + (dir / "o2").string()).code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, DuplicateKeysAndNonFiniteNumbersExitTwoWithOneLineAndWriteNothing) {
  const fs::path dir = tmp_dir("duplicates_and_infinities");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name: dup\nduration_s: 3\ncontrollers: {lqr: {}}\nduration_s: 4\n",
       ":4: duration_s: duplicate key (first at line 2)"},
      {"name: dup\nplant:\n  cart_mass_kg: 0.5\n  cart_mass_kg: 0.6\ncontrollers: {lqr: {}}\n",
       ":4: plant.cart_mass_kg: duplicate key (first at line 3)"},
      {"name: dup\ncontrollers:\n  lqr:\n    R: 1\n    R: 2\n", ":5: controllers.lqr.R: duplicate key (first at line 4)"},
      {"name: inf\ndisturbances: [{type: pulse, start_s: 1, duration_s: 0.1, amplitude_N: .inf}]\ncontrollers: {lqr: {}}\n",
       ":2: disturbances[0].amplitude_N: expected a finite number, got '.inf'"},
      {"name: nan\ndisturbances: [{type: stochastic, intensity_N2ps: .nan}]\ncontrollers: {lqr: {}}\n",
       ":2: disturbances[0].intensity_N2ps: expected a finite number > 0, got '.nan'"},
      {"name: inf\ndisturbances: [{type: pulse, start_s: 1, duration_s: -.inf, amplitude_N: 1}]\ncontrollers: {lqr: {}}\n",
       ":2: disturbances[0].duration_s: expected a finite number > 0, got '-.inf'"},
  };
  expect_bad_scenarios(dir, cases, true);
  // A duplicate inside a --set value, and the documented infinity of control.u_max still runs.
  const Result set = run("run " + scenario("impulse_1N.yaml") +
                         " --set 'disturbances=[{type: step, start_s: 1, start_s: 2, amplitude_N: 1}]' --out " +
                         (dir / "o_set").string());
  EXPECT_EQ(set.code, 2) << set.out;
  EXPECT_NE(set.out.find("--set disturbances[0].start_s: duplicate key"), std::string::npos) << set.out;
  EXPECT_EQ(std::count(set.out.begin(), set.out.end(), '\n'), 1) << set.out;
  EXPECT_FALSE(fs::exists(dir / "o_set"));
  const Result inf = run("run " + scenario("impulse_1N.yaml") + " --set control.u_max=.inf --set duration_s=1.5 --out " +
                         (dir / "o_inf").string());
  EXPECT_EQ(inf.code, 0) << inf.out;
}

// A run too long for its memory is bad input found at load, before anything runs: a duration past its range (1e7 s),
// and a trace the harness could not hold in control.trace_memory_MiB (3600 s at a 10 us physics step: 360 million
// rows, 132 GB; before, a worker set about allocating them and the run failed as controller_out_of_memory), or one
// over a lowered limit. Exit 2 within a second, one line naming the file, the line and the keys, nothing written.
TEST(Cli, ARunTooLongForItsMemoryIsRefusedAtOnceWithOneLine) {
  const fs::path dir = tmp_dir("trace_memory");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name: huge\nduration_s: 1.0e7\ncontrollers: {lqr: {}}\n",
       ":2: duration_s: expected a number in [0, 3600], got '1.0e7'"},
      {"name: fine\nduration_s: 3600\nplant: {timestep_s: 1.0e-5}\ncontrollers: {lqr: {}}\n",
       ":2: duration_s: 3600 s at plant.timestep_s = 1e-05 s is 360000000 trace rows; their trace and metrics need "
       "131836 MiB, over control.trace_memory_MiB = 2048 MiB (shorten duration_s, raise plant.timestep_s or raise "
       "control.trace_memory_MiB)"},
      {"name: long\nduration_s: 1200\ncontrol: {worker_memory_MiB: 64, trace_memory_MiB: 256}\ncontrollers: {lqr: {}}\n",
       ":2: duration_s: 1200 s at plant.timestep_s = 0.001 s is 1200000 trace rows; their trace and metrics need 440 MiB, "
       "over control.trace_memory_MiB = 256 MiB"},
  };
  for (const auto& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    expect_bad_scenarios(dir, {c}, true);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("refused in %.2f s\n", s);
    // About half a second on this project's machines (most of it ipbench starting); the bound leaves room for a loaded
    // machine, and is hours below what allocating and filling the rows would take.
    EXPECT_LT(s, 3.0) << c.first;
  }
}

TEST(Cli, FailedRunExitsOneAndStillWritesItsResults) {
  const fs::path out = tmp_dir("failing");
  // A one-newton force held forever pushes the cart to the rail end: the run fails, reported, not crashed.
  const Result r = run("run " + scenario("impulse_1N_noisefree.yaml") +
                       " --set 'disturbances=[{type: step, start_s: 0.5, amplitude_N: 30}]' --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_TRUE(m["controllers"]["lqr"]["failed"].get<bool>());
  EXPECT_FALSE(m["controllers"]["lqr"]["failure_reason"].get<std::string>().empty());
}

TEST(Cli, ExamplePluginBuiltAgainstTheInstalledSdkRunsEndToEnd) {
  ASSERT_TRUE(fs::exists(EXAMPLE_PLUGIN)) << EXAMPLE_PLUGIN;
  const Result list = run(std::string("list --plugin ") + EXAMPLE_PLUGIN);
  EXPECT_EQ(list.code, 0) << list.out;
  EXPECT_NE(list.out.find("pole_placement"), std::string::npos);
  const fs::path out = tmp_dir("plugin_run");
  const Result r = run("run " + scenario("impulse_1N_noisefree.yaml") + " --plugin " + EXAMPLE_PLUGIN +
                       " --controller lqr --controller pole_placement --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_FALSE(m["controllers"]["pole_placement"]["failed"].get<bool>());
  EXPECT_LE(m["controllers"]["pole_placement"]["max_abs_theta_rad"].get<double>(), 0.05);
  EXPECT_TRUE(fs::exists(out / "pole_placement" / "trace.csv"));
}

TEST(Cli, BrokenPluginsAreRefusedWithAClearLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {BROKEN_NO_ENTRY, "not an ipbench plugin: no entry point 'ipbench_plugin_entry'"},
      {BROKEN_WRONG_ABI, "plugin ABI 3.0 is newer than this ipbench's plugin ABI 2.2"},
      {BROKEN_OLD_ABI, "plugin uses the old C++ plugin ABI 1 ('ipbench_plugin_entry_v1')"},
      {BROKEN_MALFORMED, "malformed plugin table: 'compute' is missing"},
      {"/nonexistent/plugin.so", "plugin file not found"},
  };
  for (const auto& [path, expected] : cases) {
    const Result r = run("list --plugin " + path);
    EXPECT_EQ(r.code, 2) << path << ": " << r.out;
    EXPECT_NE(r.out.find(path + ": " + expected), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;  // one line
  }
}
