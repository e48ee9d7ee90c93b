// The plain-C plugin ABI end to end through the real binary: a C plugin, the C++ example built with g++, clang++
// and a debug-mode libstdc++, ipbench's own config messages for a plugin's keys, and how statuses, exceptions, run
// statistics and design reports cross the boundary.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_binary.hpp"

namespace fs = std::filesystem;

namespace {

using Result = ipbench::test::CommandResult;
using ipbench::test::read_json;
using ipbench::test::slurp;
using ipbench::test::write_file;

Result run(const std::string& args) { return ipbench::test::run_ipbench(args); }
using ipbench::test::tmp_dir;

std::string scenario(const std::string& name) { return std::string(IPBENCH_SOURCE_DIR) + "/scenarios/" + name; }

// metrics.json of `ipbench run scenarios/impulse_1N.yaml --plugin PLUGIN --controller CONTROLLER`.
nlohmann::json impulse_metrics(const std::string& plugin, const std::string& controller, const std::string& out_name) {
  const fs::path out = tmp_dir(out_name);
  const Result r = run("run " + scenario("impulse_1N.yaml") + " --plugin " + plugin + " --controller " + controller +
                       " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  return r.code == 0 ? read_json(out / "metrics.json") : nlohmann::json();
}

bool one_line(const std::string& s) { return std::count(s.begin(), s.end(), '\n') == 1; }

}  // namespace

TEST(Plugins, CPluginLoadsRunsAndEchoesItsKeys) {
  // Built in-tree as strict C11, and with examples/plugin_c's own CMake project against the installed SDK.
  for (const std::string plugin : {C_PLUGIN, C_PLUGIN_INSTALLED_SDK}) {
    const Result list = run("list --plugin " + plugin);
    ASSERT_EQ(list.code, 0) << list.out;
    EXPECT_NE(list.out.find("pole_placement_c\n"), std::string::npos) << list.out;
  }
  const fs::path out = tmp_dir("c_plugin_run");
  const Result r = run("run " + scenario("impulse_1N.yaml") + " --plugin " + C_PLUGIN +
                       " --controller pole_placement_c --set controllers.pole_placement_c.derivative_filter_s=0.03"
                       " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_FALSE(m["controllers"]["pole_placement_c"]["failed"].get<bool>());
  EXPECT_LE(m["controllers"]["pole_placement_c"]["max_abs_theta_rad"].get<double>(), 0.05);
  // Every value the plugin read through the host, defaults included, is in the resolved scenario.
  const std::string resolved = slurp(out / "resolved_scenario.yaml");
  EXPECT_NE(resolved.find("  pole_placement_c:\n    type: pole_placement_c\n    poles:\n      - [-2, -3, -4, -5]\n"
                          "    derivative_filter_s: 0.029999999999999999\n"),
            std::string::npos)
      << resolved;
}

TEST(Plugins, ANewerMinorVersionOfTheSameMajorLoadsAndRuns) {
  // ABI 2.7 with a field appended to its table: the host reads the 2.0 fields and ignores the rest.
  const fs::path out = tmp_dir("newer_minor");
  const Result r = run("run " + scenario("impulse_1N.yaml") + " --plugin " + NEWER_MINOR_PLUGIN +
                       " --controller pole_placement_c_2_7 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(read_json(out / "metrics.json")["controllers"]["pole_placement_c_2_7"]["failed"].get<bool>());
}

TEST(Plugins, CppExampleGivesIdenticalMetricsWithGccClangAndDebugLibstdcxx) {
  const nlohmann::json gcc = impulse_metrics(EXAMPLE_PLUGIN, "pole_placement", "cpp_gcc");
  ASSERT_TRUE(gcc.contains("controllers")) << "g++ Release build of the example";
  const std::string reference = gcc["controllers"]["pole_placement"].dump();
  EXPECT_FALSE(gcc["controllers"]["pole_placement"]["failed"].get<bool>());
  std::vector<std::pair<std::string, std::string>> others = {{"-O0 -D_GLIBCXX_DEBUG", EXAMPLE_PLUGIN_DEBUG}};
  if (std::string(EXAMPLE_PLUGIN_CLANG).empty())
    ADD_FAILURE() << "clang++ not found at configure time: the clang++ build was not compared";
  else
    others.emplace_back("clang++", EXAMPLE_PLUGIN_CLANG);
  for (const auto& [build, plugin] : others) {
    ASSERT_TRUE(fs::exists(plugin)) << plugin;
    const nlohmann::json m = impulse_metrics(plugin, "pole_placement", "cpp_other");
    ASSERT_TRUE(m.contains("controllers")) << build;
    EXPECT_EQ(m["controllers"]["pole_placement"].dump(), reference) << build;
  }
}

TEST(Plugins, CPluginAgreesWithTheCppExample) {
  const fs::path out = tmp_dir("c_vs_cpp");
  const Result r = run("run " + scenario("impulse_1N.yaml") + " --plugin " + EXAMPLE_PLUGIN + " --plugin " + C_PLUGIN +
                       " --controller pole_placement --controller pole_placement_c --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json m = read_json(out / "metrics.json");
  const nlohmann::json& cpp = m["controllers"]["pole_placement"];
  const nlohmann::json& c = m["controllers"]["pole_placement_c"];
  int compared = 0;
  for (const auto& [key, v] : cpp.items()) {
    if (key == "type") continue;
    ASSERT_TRUE(c.contains(key)) << key;
    if (v.is_number_float()) {
      const double a = v.get<double>(), b = c[key].get<double>();
      EXPECT_LE(std::abs(a - b), 1e-9 * std::max(std::abs(a), std::abs(b))) << key << ": " << a << " vs " << b;
      ++compared;
    } else {
      EXPECT_EQ(c[key], v) << key;
    }
  }
  EXPECT_GE(compared, 8);
  // The design reports (YAML text across the boundary, parsed by the host) give the same gain.
  const Result dcpp = run("design " + scenario("impulse_1N.yaml") + " --plugin " + EXAMPLE_PLUGIN +
                          " --controller pole_placement --json");
  const Result dc = run("design " + scenario("impulse_1N.yaml") + " --plugin " + C_PLUGIN +
                        " --controller pole_placement_c --json");
  ASSERT_EQ(dcpp.code, 0) << dcpp.out;
  ASSERT_EQ(dc.code, 0) << dc.out;
  const auto kcpp = nlohmann::json::parse(dcpp.out)["gains"]["K"], kc = nlohmann::json::parse(dc.out)["gains"]["K"];
  ASSERT_EQ(kcpp.size(), 1u);
  ASSERT_EQ(kcpp[0].size(), 4u);
  for (int j = 0; j < 4; ++j) {
    const double a = kcpp[0][j].get<double>(), b = kc[0][j].get<double>();
    EXPECT_LE(std::abs(a - b), 1e-9 * std::abs(a)) << "K[" << j << "]";
  }
}

TEST(Plugins, APluginsBadKeysGetTheHostsFileLineKeyMessage) {
  const fs::path dir = tmp_dir("bad_plugin_keys");
  const std::vector<std::pair<std::string, std::string>> plugins = {{EXAMPLE_PLUGIN, "pole_placement"},
                                                                    {C_PLUGIN, "pole_placement_c"}};
  for (const auto& [plugin, name] : plugins) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"derivative_filter_s: -1", ":5: controllers." + name + ".derivative_filter_s: expected a number > 0, got '-1'"},
        {"typo: 1", ":5: controllers." + name + ".typo: unknown key; expected one of: "},
        {"poles: [1, 2]", ":5: controllers." + name + ".poles: expected a 1x4 matrix"},
    };
    int i = 0;
    for (const auto& [line, expected] : cases) {
      const std::string file = write_file(dir / (name + std::to_string(i++) + ".yaml"),
                                          "name: bad\nplugins: [" + plugin + "]\ncontrollers:\n  " + name + ":\n    " +
                                              line + "\n");
      const Result r = run("run " + file + " --out " + (dir / "out").string());
      EXPECT_EQ(r.code, 2) << r.out;
      EXPECT_NE(r.out.find(file + expected), std::string::npos) << "expected '" << file + expected << "' in: " << r.out;
      EXPECT_TRUE(one_line(r.out)) << r.out;
      EXPECT_FALSE(fs::exists(dir / "out"));
    }
  }
}

TEST(Plugins, StatusesAndExceptionsCrossTheBoundaryAsRunFailures) {
  const struct {
    std::string mode, reason, detail;
  } cases[] = {
      {"failed", "controller_failed", "StepStatus::failed"},
      {"exception", "controller_exception", "deliberate exception from compute"},
      {"non_std_exception", "controller_exception", "unknown exception"},
      {"out_of_memory", "", ""},  // controller_exception or controller_out_of_memory, as the closed loop maps it
  };
  for (const auto& c : cases) {
    const fs::path out = tmp_dir("faulty_" + c.mode);
    const Result r = run("run " + scenario("impulse_1N.yaml") + " --plugin " + FAULTY_PLUGIN +
                         " --controller faulty --set controllers.faulty.mode=" + c.mode + " --out " + out.string());
    EXPECT_EQ(r.code, 1) << c.mode << ": " << r.out;
    const nlohmann::json m = read_json(out / "metrics.json")["controllers"]["faulty"];
    EXPECT_TRUE(m["failed"].get<bool>()) << c.mode;
    const std::string reason = m["failure_reason"].get<std::string>();
    if (c.reason.empty())
      EXPECT_TRUE(reason == "controller_exception" || reason == "controller_out_of_memory") << reason;
    else
      EXPECT_EQ(reason, c.reason) << c.mode;
    EXPECT_NEAR(m["failure_time_s"].get<double>(), 0.5, 1e-6) << c.mode;
    EXPECT_NE(m["failure_detail"].get<std::string>().find(c.detail), std::string::npos) << m.dump();
    // Run statistics come back through the C table: compute() ran at t = 0, 0.01, ..., 0.5.
    EXPECT_EQ(m["controller_statistics"]["steps"].get<double>(), 51.0) << m.dump();
  }
}

TEST(Plugins, ConfigureErrorsExitTwoWithOneLine) {
  const fs::path dir = tmp_dir("faulty_configure");
  const struct {
    std::string set, expected;
  } cases[] = {
      // A design failure (any exception but ConfigError) names the scenario and the controller.
      {"controllers.faulty.mode=design_error", "controllers.faulty: design failed: deliberate design failure"},
      // A ConfigError the plugin throws itself, placed with the host's where().
      {"controllers.faulty.mode=config_error", "--set controllers.faulty.mode: deliberate config error"},
      // The host's allowed-strings, integer-range and bool checks, and a child block's unknown key.
      {"controllers.faulty.mode=sometimes", "--set controllers.faulty.mode: expected one of none, failed"},
      {"controllers.faulty.repeat=11", "--set controllers.faulty.repeat: expected an integer in [0, 10]"},
      {"controllers.faulty.verbose=maybe", "--set controllers.faulty.verbose: expected true or false"},
      {"controllers.faulty.extra.colour=red", "--set controllers.faulty.extra.colour: unknown key"},
  };
  for (const auto& c : cases) {
    const Result r = run("run " + scenario("impulse_1N.yaml") + " --plugin " + FAULTY_PLUGIN +
                         " --controller faulty --set " + c.set + " --out " + (dir / "out").string());
    EXPECT_EQ(r.code, 2) << c.set << ": " << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << r.out;
    EXPECT_TRUE(one_line(r.out)) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

TEST(Plugins, DesignReportCrossesAsYamlTextIntact) {
  const Result r = run("design " + scenario("impulse_1N.yaml") + " --plugin " + FAULTY_PLUGIN +
                       " --controller faulty --set controllers.faulty.extra.note=N --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // Shortest round-trip numbers: the host reads back exactly the plugin's doubles.
  EXPECT_EQ(j["gains"]["K"][0][1].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(j["gains"]["K"][0][0].get<double>(), 0.1);
  EXPECT_TRUE(j["gains"].contains("empty"));
  EXPECT_EQ(j["scalars"]["third"].get<double>(), 1.0 / 3.0);
  EXPECT_TRUE(j["scalars"].contains("unbounded"));
  ASSERT_TRUE(j["state_space"].is_object()) << j.dump();
  EXPECT_EQ(j["state_space"]["A"][0][0].get<double>(), -100.0);
  EXPECT_EQ(j["closed_loop_poles"].size(), 5u);  // plant 4 + the report's 1 state
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_EQ(j["warnings"][0].get<std::string>(), "a \"quoted\" warning\nwith a newline and a tab\t and N");
  EXPECT_EQ(j["parameters"]["mode"], "none");  // details: top-level keys become keys of design --json
}

namespace {

// impulse_1N.yaml with a controller `other` of `type` beside its lqr.
fs::path scenario_beside_lqr(const std::string& type, const fs::path& dir) {
  const fs::path file = dir / "scenario.yaml";
  write_file(file, slurp(scenario("impulse_1N.yaml")) + "  other: {type: " + type + "}\n");
  return file;
}

// Its metrics, run in isolated workers.
nlohmann::json metrics_beside_lqr(const std::string& plugin, const std::string& type, const std::string& out_name,
                                  int* code) {
  const fs::path dir = tmp_dir(out_name);
  const fs::path file = scenario_beside_lqr(type, dir);
  const Result r = run("run " + file.string() + " --plugin " + plugin + " --out " + (dir / "out").string());
  *code = r.code;
  return fs::exists(dir / "out" / "metrics.json") ? read_json(dir / "out" / "metrics.json")["controllers"]
                                                  : nlohmann::json();
}

}  // namespace

TEST(Plugins, AnUndeclaredTrueStateReadFailsItsRunNamingTheTrueState) {
  int code = 0;
  const nlohmann::json m = metrics_beside_lqr(TRUE_STATE_UNDECLARED_PLUGIN, "true_state_undeclared", "ts_undeclared",
                                              &code);
  EXPECT_EQ(code, 1);
  ASSERT_TRUE(m.contains("other")) << m.dump();
  EXPECT_TRUE(m["other"]["failed"].get<bool>());
  EXPECT_EQ(m["other"]["failure_reason"], "controller_crashed");
  const std::string detail = m["other"]["failure_detail"].get<std::string>();
  EXPECT_NE(detail.find("read the true state (StepInput::true_state) without declaring"), std::string::npos) << detail;
  // lqr beside it is unchanged: the same metrics as alone.
  const nlohmann::json alone = impulse_metrics(TRUE_STATE_UNDECLARED_PLUGIN, "lqr", "ts_lqr_alone");
  EXPECT_FALSE(m["lqr"]["failed"].get<bool>());
  EXPECT_EQ(m["lqr"].dump(), alone["controllers"]["lqr"].dump());
}

TEST(Plugins, TheSameCodeDeclaringTheTrueStateRunsOnIt) {
  int code = 0;
  const nlohmann::json m = metrics_beside_lqr(TRUE_STATE_DECLARED_PLUGIN, "true_state_declared", "ts_declared", &code);
  EXPECT_EQ(code, 0);
  ASSERT_TRUE(m.contains("other")) << m.dump();
  EXPECT_FALSE(m["other"]["failed"].get<bool>()) << m["other"].dump();
  EXPECT_GT(m["other"]["max_abs_theta_rad"].get<double>(), 0.0);  // the pulse moved the pole: it was balanced
  EXPECT_LE(m["other"]["max_abs_theta_rad"].get<double>(), 0.1);
  const nlohmann::json alone = impulse_metrics(TRUE_STATE_DECLARED_PLUGIN, "lqr", "ts_lqr_alone2");
  EXPECT_EQ(m["lqr"].dump(), alone["controllers"]["lqr"].dump());
}

TEST(Plugins, WithoutIsolationAnUndeclaredPluginStillNeverGetsTheTrueState) {
  // Outside an isolated worker there is no guard page: the plugin sees null (here its read crashes the process, as
  // any crashing plugin does without isolation); handed the state, it would have run (the declared twin does).
  const fs::path out = tmp_dir("ts_no_isolation");
  const Result r = run("run " + scenario("impulse_1N.yaml") + " --plugin " + TRUE_STATE_UNDECLARED_PLUGIN +
                       " --controller true_state_undeclared --isolation none --out " + out.string());
  EXPECT_NE(r.code, 0) << r.out;
}

TEST(Plugins, ADiscreteDesignReportIsClosedInTheZPlane) {
  const fs::path file = scenario_beside_lqr("true_state_declared", tmp_dir("ts_design"));
  const std::string base =
      "design " + file.string() + " --plugin " + TRUE_STATE_DECLARED_PLUGIN + " --controller other --json";
  // Continuous: the static gain from the true state places the closed-loop poles at -2, -3, -4, -5 exactly.
  const Result c = run(base);
  ASSERT_EQ(c.code, 0) << c.out;
  const nlohmann::json jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jc["closed_loop_poles_plane"], "s");
  EXPECT_EQ(jc["state_space_time_base"]["type"], "continuous");
  ASSERT_EQ(jc["closed_loop_poles"].size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(jc["closed_loop_poles"][i][0].get<double>(), -5.0 + i, 1e-6) << jc.dump();
  // The same gain reported as a discrete controller at the 10 ms control period: closed with the plant under a
  // zero-order hold, its poles are inside the unit circle and near exp(p T) of the continuous design.
  const Result d = run(base + " --set controllers.other.discrete_report=true");
  ASSERT_EQ(d.code, 0) << d.out;
  const nlohmann::json jd = nlohmann::json::parse(d.out);
  EXPECT_EQ(jd["closed_loop_poles_plane"], "z");
  EXPECT_EQ(jd["state_space_time_base"]["type"], "discrete");
  EXPECT_EQ(jd["state_space_time_base"]["period_s"].get<double>(), 0.01);
  EXPECT_TRUE(jd["closed_loop_stable"].get<bool>());
  ASSERT_EQ(jd["closed_loop_poles"].size(), 4u);
  for (const auto& z : jd["closed_loop_poles"]) {
    const double mag = std::hypot(z[0].get<double>(), z[1].get<double>());
    EXPECT_LT(mag, 1.0) << jd.dump();
    EXPECT_GT(mag, std::exp(-8.0 * 0.01)) << jd.dump();  // |z| = exp(Re s T): near the design, Re s in [-5, -2]
    EXPECT_LT(mag, std::exp(-1.5 * 0.01)) << jd.dump();
  }
  ASSERT_EQ(jd["closed_loop_poles_continuous_equivalent"].size(), 4u);
  EXPECT_TRUE(jd["hinf_norm_F_to_theta"].is_null());
  // The text output labels the poles as z-plane ones.
  const Result text = run("design " + file.string() + " --plugin " + TRUE_STATE_DECLARED_PLUGIN +
                          " --controller other --set controllers.other.discrete_report=true");
  EXPECT_NE(text.out.find("closed-loop poles (z, period 0.01 s)"), std::string::npos) << text.out;
}

// A plugin that fails while it loads (a constructor that aborts or hangs, an entry "point" that is data or faults)
// costs only the worker that loads it first: exit 2, one line naming the plugin and what happened, nothing written.
TEST(Plugins, APluginThatDiesWhileLoadingIsExitTwoWithOneLineNamingIt) {
  const fs::path dir = tmp_dir("hostile_load");
  const struct {
    const char* plugin;
    const char* expected;
  } cases[] = {
      {HOSTILE_DATA_ENTRY_PLUGIN, "the plugin crashed while loading"},
      {HOSTILE_ABORT_CTOR_PLUGIN, "the plugin crashed while loading"},
      {HOSTILE_SEGV_ENTRY_PLUGIN, "the plugin crashed while loading"},
      {HOSTILE_HANG_CTOR_PLUGIN, "the plugin did not finish loading within 10 s"},
  };
  for (const auto& c : cases) {
    for (const std::string& command : {"run " + scenario("impulse_1N.yaml") + " --controller lqr --out " +
                                          (dir / "out").string(),
                                      std::string("list")}) {
      const Result r = run(command + " --plugin " + c.plugin);
      EXPECT_EQ(r.code, 2) << c.plugin << ": " << r.out;
      const std::string last = r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1);
      EXPECT_NE(last.find(c.plugin), std::string::npos) << r.out;
      EXPECT_NE(last.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << r.out;
#ifndef IPBENCH_SANITIZED  // under the sanitizers the dying worker prints its report first
      EXPECT_TRUE(one_line(r.out)) << r.out;
#endif
      EXPECT_FALSE(fs::exists(dir / "out"));
    }
  }
}

namespace {

// A copy of the C plugin at `path`, made different by `tag` bytes after its end (the loader ignores them): a
// "rebuild" with the same controller and behaviour but other contents.
void copy_plugin(const fs::path& path, const std::string& tag) {
  fs::copy_file(C_PLUGIN, path, fs::copy_options::overwrite_existing);
  std::ofstream(path, std::ios::app | std::ios::binary) << tag;
}

}  // namespace

// Each plugin's SHA-256 is part of a study's identity: shards of two builds do not merge, a journal of one build is
// not resumed with another, and the outputs' provenance records it.
TEST(Plugins, APluginRebuiltBetweenShardsOrBeforeResumeIsRefusedByItsHash) {
  const fs::path dir = tmp_dir("plugin_rebuilt");
  const fs::path plugin = dir / "libpp.so";
  const std::string sweep = write_file(dir / "s.yaml", "base_scenario: " + scenario("impulse_1N.yaml") +
                                                           "\npreset: ctms\ncontrollers: [pole_placement_c, lqr]\n"
                                                           "seeds: [1, 2, 3, 4]\n"
                                                           "axes:\n  plant.pole_mass_kg: {from: 0.1, to: 0.3, num: 6}\n");
  copy_plugin(plugin, "build A");
  const std::string common = " --plugin " + plugin.string();
  ASSERT_EQ(run("sweep " + sweep + common + " --shard 1/2 --out " + (dir / "shards").string()).code, 0);
  copy_plugin(plugin, "build B");
  ASSERT_EQ(run("sweep " + sweep + common + " --shard 2/2 --out " + (dir / "shards").string()).code, 0);
  const Result merged = run("merge " + (dir / "shards").string() + " --out " + (dir / "merged").string());
  EXPECT_EQ(merged.code, 2) << merged.out;
  EXPECT_NE(merged.out.find("plugin_sha256.pole_placement_c differs"), std::string::npos) << merged.out;
  EXPECT_TRUE(one_line(merged.out)) << merged.out;
  EXPECT_FALSE(fs::exists(dir / "merged"));

  // Both shards of build B, and the plugin rebuilt again before the merge: the merge's own load is checked too.
  ASSERT_EQ(run("sweep " + sweep + common + " --shard 1/2 --out " + (dir / "shards").string()).code, 0);
  copy_plugin(plugin, "build C");
  const Result stale = run("merge " + (dir / "shards").string() + " --out " + (dir / "merged").string());
  EXPECT_EQ(stale.code, 2) << stale.out;
  EXPECT_NE(stale.out.find("changed since the shards ran"), std::string::npos) << stale.out;
  EXPECT_FALSE(fs::exists(dir / "merged"));
  copy_plugin(plugin, "build B");
  const Result good = run("merge " + (dir / "shards").string() + " --out " + (dir / "merged").string());
  ASSERT_EQ(good.code, 0) << good.out;
  const nlohmann::json provenance = read_json(dir / "merged" / "runs.json").at("provenance");
  ASSERT_TRUE(provenance.contains("plugins")) << provenance.dump();
  EXPECT_EQ(provenance["plugins"]["pole_placement_c"]["sha256"].get<std::string>().size(), 64u) << provenance.dump();

  // A journal left by a kill, then the plugin swapped: --resume refuses it, naming the plugin.
  const fs::path killed = dir / "killed", journal = dir / ".killed.resume.jsonl";
  ipbench::test::run_command("bash -c '" + std::string(IPBENCH_BIN) + " sweep " + sweep + common +
                             " --resume --out " + killed.string() + " & pid=$!; for i in $(seq 1500); do n=$(cat " +
                             journal.string() + " 2>/dev/null | wc -l); [ \"$n\" -ge 3 ] && break; sleep 0.02; done; "
                             "kill -9 $pid; wait $pid'");
  ASSERT_TRUE(fs::exists(journal)) << "the kill came too late to test resuming";
  copy_plugin(plugin, "build D");
  const Result resumed = run("sweep " + sweep + common + " --resume --out " + killed.string());
  EXPECT_EQ(resumed.code, 2) << resumed.out;
  EXPECT_NE(resumed.out.find("plugin_sha256.pole_placement_c differs"), std::string::npos) << resumed.out;
  EXPECT_TRUE(one_line(resumed.out)) << resumed.out;
  EXPECT_FALSE(fs::exists(killed));
}

// `ipbench run` records the SHA-256 of each plugin library in metrics.json's provenance.
TEST(Plugins, RunProvenanceRecordsThePluginsHash) {
  const fs::path out = tmp_dir("plugin_provenance");
  const Result r = run("run " + scenario("impulse_1N.yaml") + " --plugin " + C_PLUGIN +
                       " --controller pole_placement_c --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json p = read_json(out / "metrics.json").at("provenance").at("plugins").at("pole_placement_c");
  EXPECT_EQ(p.at("library").get<std::string>(), fs::absolute(C_PLUGIN).lexically_normal().string());
  const std::string hash = p.at("sha256").get<std::string>();
  EXPECT_EQ(hash.size(), 64u);
  // Against the system's sha256sum, an independent implementation.
  const auto sum = ipbench::test::run_command("sha256sum " + std::string(C_PLUGIN));
  EXPECT_EQ(sum.out.substr(0, 64), hash);
}
