// `ipbench stress` end to end on a small spec with a user's own effect (gravity): the outputs are written and name
// it; --jobs 1 and 2, two shards merged, and runs killed and resumed give the same breaking points, scores and runs;
// a plugin that segfaults past an angle costs only its own runs at the levels that reach it; bad specs are exit 2
// with one line naming file, line and key, and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "run_binary.hpp"

namespace fs = std::filesystem;
using ipbench::test::file_tree;
using ipbench::test::read_json;
using ipbench::test::run_command;
using ipbench::test::run_ipbench;
using ipbench::test::slurp;
using ipbench::test::tmp_dir;
using ipbench::test::write_file;

namespace {

const std::string kScenario = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";

// Four effects, one of them the user's own (gravity, not in the defaults), 4 seeds a level in batches of 2.
std::string small_spec(const fs::path& dir) {
  return write_file(dir / "spec.yaml", R"(seeds: {count: 4, batch: 2}
only: [pole_mass, input_delay, sensor_noise, gravity]
categories: [parameters, delay, sensors]
effects:
  pole_mass: {levels: [-50, 50]}
  input_delay: {levels: [10, 20, 40, 60]}
  sensor_noise: {levels: [5, 20]}
  gravity: {category: parameters, label: gravity error, unit: "%", keys: [plant.gravity_mps2], scale: relative,
            factor: 0.01, levels: [-20, 20]}
)");
}

// What must not depend on how the work was split: everything but the provenance (whose command line names the
// shard files' absolute paths after a merge).
nlohmann::json conclusions(const fs::path& out) {
  nlohmann::json j = read_json(out / "stress.json");
  j.erase("provenance");
  return j;
}

}  // namespace

TEST(StressCli, AUsersSpecWithItsOwnEffectWritesEveryOutput) {
  const fs::path dir = tmp_dir("stress_outputs");
  const std::string spec = small_spec(dir);
  const auto r = run_ipbench("stress " + kScenario + " --spec " + spec + " --preset ctms --controller lqr --controller pid --out " +
                             (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"stress.csv", "stress.json", "breaking_points.csv", "summary.md", "resolved_stress.yaml",
                        "resolved_scenario.yaml", "scores.png", "stress_gravity.png", "stress_input_delay.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const nlohmann::json j = read_json(dir / "out" / "stress.json");
  ASSERT_TRUE(j["breaking_points"]["lqr"].contains("gravity"));
  EXPECT_TRUE(j["breaking_points"]["lqr"]["gravity"].contains("low"));
  EXPECT_TRUE(j["breaking_points"]["lqr"]["gravity"].contains("high"));
  EXPECT_NE(slurp(dir / "out" / "summary.md").find("gravity error [%]"), std::string::npos);
  // Episodes: fewer than the full grid, and counted from the rows of stress.csv.
  const std::size_t episodes = j["episodes"]["run"].get<std::size_t>();
  EXPECT_LT(episodes, j["episodes"]["full_grid"].get<std::size_t>());
  std::istringstream csv(slurp(dir / "out" / "stress.csv"));
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, episodes + 1);
  // Every level's share is its successes out of its runs, with the Wilson interval around it.
  for (const auto& l : j["levels"]) {
    if (l["runs"].get<int>() == 0) continue;
    const double share = l["share"].get<double>();
    EXPECT_DOUBLE_EQ(share, l["successes"].get<double>() / l["runs"].get<double>());
    EXPECT_LE(l["share_wilson95"][0].get<double>(), share);
    EXPECT_GE(l["share_wilson95"][1].get<double>(), share);
  }
  // The input delay ladder refines by bisection on the 1 ms grid: its breaking point is a whole number of ms
  // whose next millisecond fails (when it broke within the ladder).
  for (const char* c : {"lqr", "pid"}) {
    const nlohmann::json& b = j["breaking_points"][c]["input_delay"]["up"];
    if (b["every_level_passed"].get<bool>() || b["level"].is_null()) continue;
    const double level = b["level"].get<double>();
    EXPECT_EQ(level, std::round(level)) << c;
    EXPECT_EQ(std::stod(b["first_failing_level"].get<std::string>()), level + 1) << c;
  }
}

TEST(StressCli, JobsShardsAndResumeGiveTheSameConclusions) {
  const fs::path dir = tmp_dir("stress_same");
  const std::string spec = small_spec(dir);
  const std::string base = "stress " + kScenario + " --spec " + spec + " --preset ctms --controller lqr --controller pid";
  ASSERT_EQ(run_ipbench(base + " --jobs 1 --out " + (dir / "one").string()).code, 0);
  ASSERT_EQ(run_ipbench(base + " --jobs 2 --out " + (dir / "two").string()).code, 0);
  EXPECT_TRUE(file_tree(dir / "one") == file_tree(dir / "two"));
  // Two shards (the ladders dealt between them) and their merge.
  for (const char* k : {"1/2", "2/2"}) ASSERT_EQ(run_ipbench(base + " --shard " + k + " --out " + (dir / "shards").string()).code, 0);
  const auto m = run_ipbench("merge " + (dir / "shards").string() + " --out " + (dir / "merged").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(conclusions(dir / "one"), conclusions(dir / "merged"));
  EXPECT_EQ(slurp(dir / "one" / "stress.csv"), slurp(dir / "merged" / "stress.csv"));
  EXPECT_EQ(slurp(dir / "one" / "breaking_points.csv"), slurp(dir / "merged" / "breaking_points.csv"));
  // A merge with one shard missing is refused.
  fs::remove(dir / "shards" / "shard-2-of-2.json");
  const auto missing = run_ipbench("merge " + (dir / "shards").string() + " --out " + (dir / "merged2").string());
  EXPECT_EQ(missing.code, 2) << missing.out;
  // Killed twice mid-run (SIGKILL once the journal holds a few runs, then more), then resumed.
  const fs::path killed = dir / "killed", journal = dir / ".killed.resume.jsonl";
  auto run_and_kill_after = [&](int lines) {
    run_command("bash -c '" + std::string(IPBENCH_BIN) + " " + base + " --jobs 2 --resume --out " + killed.string() +
                " & pid=$!; for i in $(seq 1500); do n=$(cat " + journal.string() +
                " 2>/dev/null | wc -l); [ \"$n\" -ge " + std::to_string(lines) +
                " ] && break; sleep 0.02; done; kill -9 $pid; wait $pid'");
  };
  run_and_kill_after(6);
  run_and_kill_after(30);
  ASSERT_TRUE(fs::exists(journal)) << "the kills came too late to test resuming";
  const auto r = run_ipbench(base + " --jobs 2 --resume --out " + killed.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("resumed"), std::string::npos) << r.out;
  EXPECT_TRUE(file_tree(dir / "one") == file_tree(killed));
  EXPECT_FALSE(fs::exists(journal));
}

TEST(StressCli, APluginThatSegfaultsAtOneLevelCostsOnlyItsOwnRunsThere) {
  const fs::path dir = tmp_dir("stress_segv");
  const std::string plugin = TRUE_STATE_PLUGIN;
  // Its peak angle on the nominal scenario; it dies from SIGSEGV past 1.5 times that, which a 3 N pulse reaches.
  const auto nominal = run_ipbench("--plugin " + plugin + " run " + kScenario + " --preset ctms --controller true_state_declared --out " +
                                   (dir / "nominal").string());
  ASSERT_EQ(nominal.code, 0) << nominal.out;
  const double peak = read_json(dir / "nominal" / "metrics.json")["controllers"]["true_state_declared"]["max_abs_theta_rad"].get<double>();
  const std::string spec = write_file(dir / "spec.yaml", R"(seeds: {count: 2, batch: 2}
success: {max_abs_theta_rad: 0.7, settled: false}
only: [pole_mass, pulse_amplitude]
categories: [parameters, disturbance]
effects:
  pole_mass: {levels: [-15, 15]}
  pulse_amplitude: {levels: [3, 6], refine: 0}
)");
  const auto r = run_ipbench("--plugin " + plugin + " stress " + kScenario + " --spec " + spec +
                             " --preset ctms --controller true_state_declared --controller lqr --set controllers.true_state_declared."
                             "segfault_above_theta_rad=" + std::to_string(1.5 * peak) +
                             // Under the sanitizers a crash is reported (and symbolized) before the worker dies, which
                             // can take longer than the default 1 s deadline of one compute() on a loaded machine.
                             " --set control.step_deadline_s=60 --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;  // a controller's own fault: exit 1, the outputs written
  const nlohmann::json j = read_json(dir / "out" / "stress.json");
  int crashed = 0;
  std::string failures;  // every failed run, printed when the count is wrong
  std::istringstream csv(slurp(dir / "out" / "stress.csv"));
  std::string line;
  std::getline(csv, line);  // controller,effect,category,side,level,value,seed,success,failed,failure_reason,...
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    ASSERT_GE(cells.size(), 10u) << line;
    const bool crash = cells[9] == "controller_crashed";
    if (cells[8] == "true") failures += line + "\n";
    crashed += crash;
    if (crash) {
      EXPECT_EQ(cells[0], "true_state_declared");
      EXPECT_EQ(cells[1], "pulse_amplitude");
      EXPECT_EQ(cells[4], "3");
    }
  }
  EXPECT_EQ(crashed, 2) << failures;  // both seeds at 3 N; 6 N is beyond the breaking point and never runs
  const nlohmann::json& b = j["breaking_points"];
  EXPECT_EQ(b["true_state_declared"]["pulse_amplitude"]["up"]["level_text"], "nominal");
  EXPECT_EQ(b["true_state_declared"]["pulse_amplitude"]["up"]["first_failing_level"], "3");
  // Its other ladder and the other controller are untouched.
  EXPECT_TRUE(b["true_state_declared"]["pole_mass"]["low"]["every_level_passed"].get<bool>());
  EXPECT_TRUE(b["lqr"]["pole_mass"]["high"]["every_level_passed"].get<bool>());
  EXPECT_TRUE(b["lqr"]["pulse_amplitude"]["up"]["nominal_passed"].get<bool>());
}

TEST(StressCli, BadSpecsAreExitTwoWithOneLineAndNothingWritten) {
  const fs::path dir = tmp_dir("stress_bad");
  struct Case {
    std::string yaml, expect;
  };
  const std::vector<Case> cases = {
      {"effects:\n  wind: {keys: [plant.cart_mass_kg], levels: [1, 2]}\n", "effects.wind.category"},
      {"effects:\n  cart_mass: {levels: [-50, big]}\n", "effects.cart_mass.levels: expected a list of numbers"},
      {"effects:\n  cart_mass: {levels: [-50, -50]}\n", "distinct levels"},
      {"effects:\n  wind: {category: disturbance, keys: [plant.no_such_key], levels: [1, 2]}\n", "plant.no_such_key"},
      {"effects:\n  cart_mass: {colour: red}\n", "effects.cart_mass.colour"},
      {"threshold: 1.5\n", "threshold"},
      {"only: [no_such_effect]\n", "no_such_effect"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string spec = write_file(dir / ("bad" + std::to_string(i) + ".yaml"), cases[i].yaml);
    const fs::path out = dir / ("out" + std::to_string(i));
    const auto r = run_ipbench("stress " + kScenario + " --spec " + spec + " --preset ctms --controller lqr --out " + out.string());
    EXPECT_EQ(r.code, 2) << cases[i].yaml << r.out;
    EXPECT_NE(r.out.find(cases[i].expect), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(spec + ":"), std::string::npos) << "names the file: " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(StressCli, Table4TakesTheBreakingPointsAndScoresAsRows) {
  const fs::path dir = tmp_dir("stress_table4");
  const std::string spec = write_file(dir / "spec.yaml", R"(seeds: {count: 2, batch: 2}
only: [pole_mass, input_delay]
categories: [parameters, delay]
effects:
  pole_mass: {levels: [-50, 50], refine: 0}
  input_delay: {levels: [10, 20, 40]}
)");
  ASSERT_EQ(run_ipbench("stress " + kScenario + " --spec " + spec +
                        " --preset ctms --controller lqr --controller pid --no-figures --out " + (dir / "stress" / "ctms").string())
                .code,
            0);
  const std::string small_spec = std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/small_spec.yaml";
  const auto t = run_ipbench("table4 --spec " + small_spec + " --preset ctms --controller lqr --controller pid --no-figures --stress " +
                             (dir / "stress").string() + " --out " + (dir / "table").string());
  ASSERT_EQ(t.code, 0) << t.out;
  const nlohmann::json stress = read_json(dir / "stress" / "ctms" / "stress.json");
  const nlohmann::json table = read_json(dir / "table" / "ctms" / "table4.json");
  std::map<std::string, nlohmann::json> rows;
  for (const auto& r : table["rows"]) rows[r["metric"].get<std::string>()] = r;
  ASSERT_TRUE(rows.count("stress_breaking_input_delay_ms")) << table["rows"].dump();
  ASSERT_TRUE(rows.count("stress_breaking_pole_mass_low_percent"));
  ASSERT_TRUE(rows.count("stress_score"));
  for (const char* c : {"lqr", "pid"}) {
    const nlohmann::json& b = stress["breaking_points"][c]["input_delay"]["up"];
    const nlohmann::json cell = rows["stress_breaking_input_delay_ms"]["values"][c]["ours"];
    if (b["every_level_passed"].get<bool>()) EXPECT_EQ(cell, ">= " + b["level_text"].get<std::string>()) << c;
    else EXPECT_EQ(cell, b["level"]) << c;
    EXPECT_EQ(rows["stress_score"]["values"][c]["ours"], stress["scores"][c]["score"]) << c;
  }
  EXPECT_EQ(table["provenance"]["stress_from"], (dir / "stress" / "ctms").string());
  // A folder with no <preset>/stress.json (here: the table's own output) is refused with one line.
  const auto bad = run_ipbench("table4 --spec " + small_spec + " --preset ctms --no-figures --stress " + (dir / "table").string() +
                               " --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("no <preset>/stress.json"), std::string::npos) << bad.out;
}
