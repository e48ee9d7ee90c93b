// `ipbench table4` and `merge` through the real binary, on a small work list: determinism across workers and
// shards, every controller (and a plugin) gets a column, numbers agree with `ipbench run`, figures are written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "table4/rows.hpp"
#include "run_binary.hpp"
#include "sim/metric_descriptors.hpp"
#include "../sim/test_helpers.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& args, std::string* output = nullptr) {
  const ipbench::test::CommandResult r = ipbench::test::run_command(std::string(IPBENCH_BIN) + " " + args);
  if (output) *output = r.out;
  return r.code;
}

using ipbench::test::slurp;

const std::string kSpec = std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/small_spec.yaml";
const std::string kCommon = " --spec " + kSpec + " --preset ctms --no-figures --plugin " + EXAMPLE_PLUGIN;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(IPBENCH_TEST_TMP) / name;
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(Table4, SameBytesForOneTwoWorkersAndFourMergedShards) {
  const fs::path a = fresh("jobs1"), b = fresh("jobs2"), shards = fresh("shards"), merged = fresh("merged");
  std::string out;
  ASSERT_EQ(run("table4" + kCommon + " --jobs 1 --out " + a.string(), &out), 0) << out;
  ASSERT_EQ(run("table4" + kCommon + " --jobs 2 --out " + b.string(), &out), 0) << out;
  for (int k = 1; k <= 4; ++k)
    ASSERT_EQ(run("table4" + kCommon + " --jobs 1 --shard " + std::to_string(k) + "/4 --out " + shards.string(), &out), 0)
        << out;
  ASSERT_EQ(run("merge " + shards.string() + " --spec " + kSpec + " --no-figures --plugin " + EXAMPLE_PLUGIN +
                    " --out " + merged.string(),
                &out),
            0)
      << out;
  const std::string csv = slurp(a / "ctms" / "table4.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv, slurp(b / "ctms" / "table4.csv"));
  EXPECT_EQ(csv, slurp(merged / "ctms" / "table4.csv"));
  EXPECT_EQ(slurp(a / "ctms" / "table4.md"), slurp(merged / "ctms" / "table4.md"));
  EXPECT_EQ(slurp(a / "ctms" / "table4.json"), slurp(b / "ctms" / "table4.json"));
  // A missing shard is an error, not a silently partial table.
  fs::remove(shards / "shard-3-of-4.json");
  EXPECT_EQ(run("merge " + shards.string() + " --spec " + kSpec + " --no-figures --plugin " + EXAMPLE_PLUGIN +
                    " --out " + fresh("partial").string(),
                &out),
            2)
      << out;
  EXPECT_NE(out.find("missing result"), std::string::npos) << out;
}

TEST(Table4, EveryControllerAndThePluginHaveAColumnAndNumbersMatchIpbenchRun) {
  const fs::path dir = fresh("columns");
  std::string out;
  ASSERT_EQ(run("table4" + kCommon + " --out " + dir.string(), &out), 0) << out;
  const nlohmann::json table = nlohmann::json::parse(slurp(dir / "ctms" / "table4.json"));
  std::string names;
  ASSERT_EQ(run("list --plugin " + std::string(EXAMPLE_PLUGIN), &names), 0);
  std::istringstream listed(names);
  std::string name;
  int count = 0;
  const auto controllers = table["controllers"].get<std::vector<std::string>>();
  while (listed >> name) {
    ++count;
    EXPECT_NE(std::find(controllers.begin(), controllers.end(), name), controllers.end()) << name;
  }
  EXPECT_EQ(static_cast<int>(controllers.size()), count);
  EXPECT_NE(std::find(controllers.begin(), controllers.end(), "pole_placement"), controllers.end());
  // The nominal row equals a separate `ipbench run` of the same scenario.
  const fs::path single = fresh("single");
  ASSERT_EQ(run("run " + std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/small_base.yaml --preset ctms --plugin " +
                    EXAMPLE_PLUGIN + " --controller lqr --controller pole_placement --out " + single.string(),
                &out),
            0)
      << out;
  const nlohmann::json metrics = nlohmann::json::parse(slurp(single / "metrics.json"));
  for (const auto& row : table["rows"]) {
    const std::string metric = row["metric"];
    const char* key = metric == "overshoot_peak_rad"    ? "overshoot_rad"
                      : metric == "undershoot_peak_rad" ? "undershoot_rad"
                      : metric == "settling_time_s"     ? "settling_time_s"
                      : metric == "control_energy"  ? "control_energy"
                                                        : nullptr;
    if (!key) continue;
    for (const std::string c : {"lqr", "pole_placement"})
      EXPECT_EQ(row["values"][c]["ours"], metrics["controllers"][c][key]) << metric << " " << c;
  }
}

TEST(Table4, FiguresAreWrittenAsPng) {
  const fs::path dir = fresh("figures");
  std::string out;
  ASSERT_EQ(run("table4 --spec " + kSpec + " --preset paper --out " + dir.string(), &out), 0) << out;
  for (const char* f : {"fig2_open_loop.png", "fig5_states.png", "fig6_control.png", "fig7_forces.png",
                        "fig8_poles.png", "fig9_bode.png"}) {
    const std::string png = slurp(dir / "paper" / "figures" / f);
    ASSERT_GT(png.size(), 10000u) << f;
    EXPECT_EQ(png.substr(1, 3), "PNG") << f;
  }
}

TEST(Table4, BadShardAndSpecAreBadInput) {
  std::string out;
  EXPECT_EQ(run("table4 --spec " + kSpec + " --shard 5/4 --out " + fresh("bad").string(), &out), 2) << out;
  EXPECT_EQ(run("table4 --spec /nonexistent.yaml --out " + fresh("bad2").string(), &out), 2) << out;
  EXPECT_FALSE(fs::exists(fs::path(IPBENCH_TEST_TMP) / "bad2"));
  // An infinite bisection bound, a non-finite noise level and a duplicate key: exit 2 naming the key, nothing written.
  const fs::path dir = fresh("bad_specs");
  fs::create_directories(dir);
  fs::copy_file(std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/small_base.yaml", dir / "small_base.yaml");
  const std::string spec = slurp(kSpec);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"max_N: 50.0", "max_N: .inf"}, {"noise_levels_percent: [0, 5]", "noise_levels_percent: [0, .nan]"},
      {"stable_range_rad: 0.05", "stable_range_rad: 0.05\nstable_range_rad: 0.04"}};
  for (const auto& [from, to] : cases) {
    std::string bad = spec;
    bad.replace(bad.find(from), from.size(), to);
    std::ofstream(dir / "spec.yaml") << bad;
    EXPECT_EQ(run("table4 --spec " + (dir / "spec.yaml").string() + " --out " + (dir / "out").string(), &out), 2)
        << to << ": " << out;
    const std::string key = to.substr(0, to.find(':'));
    EXPECT_NE(out.find(key), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << "one line: " << out;
    EXPECT_FALSE(fs::exists(dir / "out")) << to;
  }
}

TEST(Table4, LabelsFollowTheSpecAndTheResolvedSpecEchoesEveryValue) {
  // The small spec with another stable range and pulse length, and a base scenario with another force and
  // steady-state window: the labels must say so, not the paper's defaults.
  const fs::path dir = fresh("labels");
  fs::create_directories(dir);
  std::string base = slurp(std::string(IPBENCH_SOURCE_DIR) + "/tests/table4/data/small_base.yaml");
  base.replace(base.find("amplitude_N: 1.0"), 16, "amplitude_N: 0.5");
  base += "metrics: {steady_window_s: 0.5}\n";
  std::ofstream(dir / "base.yaml") << base;
  std::ofstream(dir / "spec.yaml") << "base_scenario: base.yaml\nstable_range_rad: 0.04\nnoise_levels_percent: [0, 5]\n"
                                      "pulse_bisection: {duration_s: 0.2, max_N: 20.0, relative_tolerance: 0.1}\n"
                                      "monte_carlo: {plants: 3, seed: 7}\n"
                                      "initial_angle_bisection: {max_rad: 0.2, relative_tolerance: 0.2, duration_s: 3.0}\n"
                                      "figure_forces_N: [1, 3]\n";
  std::string out;
  ASSERT_EQ(run("table4 --spec " + (dir / "spec.yaml").string() + " --preset ctms --no-figures --jobs 2 --out " +
                    (dir / "out").string(),
                &out),
            0)
      << out;
  const std::string md = slurp(dir / "out" / "ctms" / "table4.md");
  EXPECT_NE(md.find("| largest 0.2 s pulse keeping abs(theta) <= 0.04 rad |"), std::string::npos) << md;
  EXPECT_NE(md.find("Monte Carlo: share of 3 plants (+/-30 %) within 0.04 rad"), std::string::npos) << md;
  EXPECT_NE(md.find("steady-state error, mean abs(theta) over the last 0.5 s"), std::string::npos) << md;
  EXPECT_NE(md.find("| applied force | N | 1 / 0.5 |"), std::string::npos) << md;
  // The only "0.05 rad" left is theta's noise full scale in the caption.
  EXPECT_EQ(md.find("0.05 rad"), md.find("theta 0.05 rad") + 6) << md;
  EXPECT_EQ(md.find("0.05 rad", md.find("0.05 rad") + 1), std::string::npos) << md;
  const std::string spec = slurp(dir / "out" / "ctms" / "resolved_table4_spec.yaml");
  EXPECT_NE(spec.find("noise_levels_percent: [0, 5]"), std::string::npos) << spec;
  EXPECT_NE(spec.find("figure_forces_N: [1, 3]"), std::string::npos) << spec;
  EXPECT_NE(spec.find("uncertainty: 0.2999"), std::string::npos) << spec;  // a default, echoed
}

// The shards record their study (spec, --controller, --set, --plugin): `merge DIR` alone reproduces the
// unsharded run, and shards of different command lines are refused before anything is written.
TEST(Table4, ShardsOfOneControllerMergeIntoTheUnshardedBytesAndShardsOfOtherSetsAreRefused) {
  const fs::path whole = fresh("lqr-whole"), shards = fresh("lqr-shards"), merged = fresh("lqr-merged");
  const std::string common = " --spec " + kSpec + " --preset ctms --no-figures --controller lqr --jobs 1";
  std::string out;
  ASSERT_EQ(run("table4" + common + " --out " + whole.string(), &out), 0) << out;
  for (int k = 1; k <= 2; ++k)
    ASSERT_EQ(run("table4" + common + " --shard " + std::to_string(k) + "/2 --out " + shards.string(), &out), 0) << out;
  ASSERT_EQ(run("merge " + shards.string() + " --out " + merged.string(), &out), 0) << out;
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(whole / "ctms")) {
    if (e.path().filename() == "timing.csv") continue;  // wall time
    ++files;
    EXPECT_EQ(slurp(e.path()), slurp(merged / "ctms" / e.path().filename())) << e.path().filename();
  }
  EXPECT_GE(files, 4u);
  // Shard 2 again with another --set: the merge names what differs, writes nothing and exits 2.
  const fs::path mixed = fresh("lqr-mixed"), nothing = fresh("lqr-nothing");
  fs::create_directories(mixed);
  fs::copy_file(shards / "shard-1-of-2.json", mixed / "shard-1-of-2.json");
  const fs::path other = fresh("lqr-other");
  ASSERT_EQ(run("table4" + common + " --set control.u_max=50 --shard 2/2 --out " + other.string(), &out), 0) << out;
  fs::copy_file(other / "shard-2-of-2.json", mixed / "shard-2-of-2.json");
  EXPECT_EQ(run("merge " + mixed.string() + " --out " + nothing.string(), &out), 2) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_NE(out.find("another study"), std::string::npos) << out;
  EXPECT_NE(out.find("overrides.sets"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(nothing));
  // A merge's own --set must repeat what the shards recorded.
  EXPECT_EQ(run("merge " + shards.string() + " --set control.u_max=50 --out " + nothing.string(), &out), 2) << out;
  EXPECT_FALSE(fs::exists(nothing));
}

TEST(Table4, ResumeAfterKillsFinishesWithTheSameBytesAsAnUninterruptedRun) {
  const fs::path whole = fresh("resume-whole"), killed = fresh("resume-killed");
  std::string out;
  ASSERT_EQ(run("table4" + kCommon + " --jobs 2 --out " + whole.string(), &out), 0) << out;
  // SIGKILL once the journal holds a few and then more items; each restart resumes from what the last one left.
  const fs::path journal = killed / ".table4.resume.jsonl";
  auto run_and_kill_after = [&](int lines, const std::string& extra) {
    ipbench::test::run_command("bash -c '" + std::string(IPBENCH_BIN) + " table4" + kCommon + extra + " --out " +
                               killed.string() + " & pid=$!; for i in $(seq 1200); do n=$(cat " + journal.string() +
                               " 2>/dev/null | wc -l); [ \"$n\" -ge " + std::to_string(lines) +
                               " ] && break; sleep 0.05; done; kill -9 $pid; wait $pid'");
  };
  run_and_kill_after(4, " --jobs 2 --resume");
  run_and_kill_after(20, " --jobs 2 --resume");
  ASSERT_TRUE(fs::exists(journal)) << "the kills came too late to test resuming";
  ASSERT_EQ(run("table4" + kCommon + " --jobs 2 --resume --out " + killed.string(), &out), 0) << out;
  EXPECT_NE(out.find("done before, resumed"), std::string::npos) << out;
  EXPECT_EQ(out.find("table4: 0 items done before"), std::string::npos) << out;
  for (const auto& e : fs::directory_iterator(whole / "ctms")) {
    if (e.path().filename() == "timing.csv") continue;  // wall time
    EXPECT_EQ(slurp(e.path()), slurp(killed / "ctms" / e.path().filename())) << e.path().filename();
  }
  EXPECT_FALSE(fs::exists(journal));  // a finished run leaves no journal
  // A journal of another run (here: another --set) is not silently mixed in.
  run_and_kill_after(3, " --jobs 2");
  EXPECT_EQ(run("table4" + kCommon + " --set control.u_max=50 --resume --out " + killed.string(), &out), 2) << out;
  EXPECT_NE(out.find("another table4 run"), std::string::npos) << out;
}

TEST(Table4, SetAndControllerConfigurePluginsAndBuiltinsAndBadValuesAreBadInput) {
  const fs::path d = fresh("set"), e = fresh("set-default");
  std::string out;
  ASSERT_EQ(run("table4" + kCommon + " --controller lqr --controller pole_placement"
                " --set controllers.pole_placement.poles=[-3,-4,-5,-6] --out " + d.string(), &out), 0)
      << out;
  ASSERT_EQ(run("table4" + kCommon + " --controller lqr --controller pole_placement --out " + e.string(), &out), 0) << out;
  const nlohmann::json t = ipbench::test::read_json(d / "ctms" / "table4.json");
  EXPECT_EQ(t["controllers"], nlohmann::json({"lqr", "pole_placement"}));
  // The set value reached the plugin: it is in the resolved scenario, and the plugin's numbers changed, lqr's not.
  const std::string resolved = slurp(d / "ctms" / "resolved_scenario.yaml");
  EXPECT_NE(resolved.find("-6"), std::string::npos) << resolved;
  const nlohmann::json u = ipbench::test::read_json(e / "ctms" / "table4.json");
  for (size_t i = 0; i < t["rows"].size(); ++i) {
    EXPECT_EQ(t["rows"][i]["values"]["lqr"], u["rows"][i]["values"]["lqr"]);
    if (t["rows"][i]["metric"] == "settling_time_s")
      EXPECT_NE(t["rows"][i]["values"]["pole_placement"], u["rows"][i]["values"]["pole_placement"]);
  }
  EXPECT_EQ(run("table4" + kCommon + " --set controllers.pole_placement.poles=oops --out " + fresh("bad-set").string(),
                &out),
            2)
      << out;
  EXPECT_NE(out.find("--set controllers.pole_placement.poles"), std::string::npos) << out;
  EXPECT_EQ(run("table4" + kCommon + " --controller nosuch --out " + fresh("bad-controller").string(), &out), 2) << out;
  EXPECT_NE(out.find("--controller nosuch"), std::string::npos) << out;
}

TEST(Table4, RowsOfOneMetricTakeItsLabelUnitDirectionAndMeaning) {
  // build_rows on made-up results: a row that is one metric of one item reads that metric's key and takes its
  // descriptor's label, unit and direction (src/sim/metric_descriptors.hpp), its meaning where it has no own words.
  using ipbench::table4::Item;
  using ipbench::table4::Task;
  using ipbench::sim::MetricId;
  ipbench::table4::Table4Spec spec;
  spec.stable_range_rad = 0.05;
  spec.noise_levels = {1.0};
  spec.mc_plants = 1;
  const ipbench::sim::Scenario base = ipbench::test::scenario_from(ipbench::test::kImpulseYaml);
  nlohmann::json run = {{"within_stable_range", true}, {"largest_passing", 1.0}, {"linear", false}};
  double v = 1.0;
  for (const auto& d : ipbench::sim::metric_descriptors()) run[std::string(d.name)] = v++;
  run["failed"] = false;
  run["failure_reason"] = "";
  std::map<std::string, nlohmann::json> results;
  for (const auto& [task, n] : std::vector<std::pair<Task, int>>{
           {Task::nominal, 1}, {Task::noise, 1}, {Task::pulse, 1}, {Task::angle, 1}, {Task::linear, 1}, {Task::monte_carlo, 1}})
    for (int i = 0; i < n; ++i) results[Item{"ctms", "lqr", task, i}.id()] = run;
  const auto rows = ipbench::table4::build_rows(spec, base, "ctms", {"lqr"}, results);
  auto row = [&](const std::string& key) -> const ipbench::table4::Row& {
    const auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.key == key; });
    EXPECT_NE(it, rows.end()) << key;
    return *it;
  };
  const std::vector<std::pair<std::string, MetricId>> one_metric{
      {"settling_time_s", MetricId::settling_time_s},       {"overshoot_peak_rad", MetricId::overshoot_rad},
      {"undershoot_peak_rad", MetricId::undershoot_rad},    {"steady_state_error_rad", MetricId::steady_state_error_rad},
      {"failed", MetricId::failed},                         {"peak_rad_noise_1", MetricId::max_abs_theta_rad},
      {"settling_time_s_noise_1", MetricId::settling_time_s}, {"control_energy", MetricId::control_energy},
      {"max_abs_u", MetricId::max_abs_u}};
  for (const auto& [key, id] : one_metric) {
    const auto& d = ipbench::sim::metric(id);
    const auto& r = row(key);
    EXPECT_EQ(r.values.at("lqr"), run[std::string(d.name)]) << key;
    EXPECT_EQ(r.unit, d.unit) << key;
    EXPECT_EQ(r.label.rfind(std::string(d.label), 0), 0u) << key << ": " << r.label;
    EXPECT_EQ(static_cast<int>(r.better), static_cast<int>(d.better)) << key;
  }
  for (const auto& [key, id] : {std::pair<std::string, MetricId>{"overshoot_peak_rad", MetricId::overshoot_rad},
                                {"undershoot_peak_rad", MetricId::undershoot_rad},
                                {"control_energy", MetricId::control_energy}})
    EXPECT_EQ(row(key).definition, "base scenario: " + std::string(ipbench::sim::metric(id).meaning)) << key;
  // The words as Table 4 has always printed them.
  EXPECT_EQ(row("overshoot_peak_rad").label, "overshoot peak");
  EXPECT_EQ(row("control_energy").label, "control effort, integral of u^2");
  EXPECT_EQ(row("control_energy").unit, "N^2 s");
  EXPECT_EQ(row("control_energy").definition, "base scenario: integral of u^2 over the run");
  EXPECT_EQ(row("peak_rad_noise_1").label, "peak abs(theta) at 1 % noise");
  EXPECT_EQ(row("steady_state_error_rad").label, "steady-state error, mean abs(theta) over the last 1 s");
}
