// `ipbench sweep` end to end: the pole-mass sweep equals `ipbench run` with the same --set values, any
// --jobs, isolation and sharding give the same bytes, Latin-hypercube samples fill their strata, the plots are
// written, and bad sweep files are exit 2 with one line naming file, line and key, nothing written. The Wilson
// interval and the quantiles are checked against published values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "stats/stats.hpp"
#include "sim/metric_descriptors.hpp"
#include "run_binary.hpp"

namespace fs = std::filesystem;
using ipbench::test::read_json;
using ipbench::test::run_ipbench;
using ipbench::test::slurp;
using ipbench::test::file_tree;
using ipbench::test::tmp_dir;
using ipbench::test::write_file;

namespace {

const std::string kScenario = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";

std::string pole_mass_sweep(const fs::path& dir) {
  return write_file(dir / "pole_mass.yaml", "base_scenario: " + kScenario +
                                                "\npreset: ctms\ncontrollers: [lqr, pid, hinf]\nseeds: [1, 2]\n"
                                                "axes:\n  plant.pole_mass_kg: [0.1, 0.15, 0.2, 0.25, 0.3]\n");
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(SweepStats, WilsonIntervalMatchesPublishedValues) {
  // Brown, Cai & DasGupta (2001) / any statistics table: 95 % Wilson intervals.
  auto [lo, hi] = ipbench::stats::wilson_interval(5, 10);
  EXPECT_NEAR(lo, 0.2366, 5e-5);
  EXPECT_NEAR(hi, 0.7634, 5e-5);
  std::tie(lo, hi) = ipbench::stats::wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.2775, 5e-5);
  std::tie(lo, hi) = ipbench::stats::wilson_interval(200, 200);
  EXPECT_NEAR(lo, 0.9812, 5e-5);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  std::tie(lo, hi) = ipbench::stats::wilson_interval(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

TEST(SweepStats, QuantilesInterpolateLikeNumPy) {
  const std::vector<double> v{1, 2, 3, 4, 10};
  EXPECT_DOUBLE_EQ(ipbench::stats::quantile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(ipbench::stats::quantile(v, 0.05), 1.2);   // numpy.quantile([1,2,3,4,10], 0.05)
  EXPECT_DOUBLE_EQ(ipbench::stats::quantile(v, 0.95), 8.8);   // numpy.quantile(..., 0.95)
  EXPECT_DOUBLE_EQ(ipbench::stats::quantile(v, 1.0), 10.0);
  EXPECT_TRUE(std::isnan(ipbench::stats::quantile({}, 0.5)));
}

TEST(SweepCli, PoleMassSweepRowsEqualIpbenchRunWithTheSameSetValues) {
  const fs::path dir = tmp_dir("sweep_pole_mass");
  const std::string sweep = pole_mass_sweep(dir);
  const auto r = run_ipbench("sweep " + sweep + " --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = csv_rows(slurp(dir / "out" / "runs.csv"));
  ASSERT_EQ(rows.size(), 31u);  // header + 5 masses x 3 controllers x 2 seeds
  const auto& h = rows[0];
  auto col = [&](const std::string& name) { return std::find(h.begin(), h.end(), name) - h.begin(); };
  ASSERT_EQ(h[1], "plant.pole_mass_kg");
  const auto peak = col("max_abs_theta_rad"), settling = col("settling_time_s"), energy = col("control_energy");
#ifdef IPBENCH_SANITIZED
  const std::vector<std::size_t> check{1, 14, 30};  // the sanitizers see the same code on three rows
#else
  std::vector<std::size_t> check;
  for (std::size_t i = 1; i < rows.size(); ++i) check.push_back(i);
#endif
  for (std::size_t i : check) {
    const auto& row = rows[i];
    const fs::path out = dir / ("run" + std::to_string(i));
    ASSERT_EQ(run_ipbench("run " + kScenario + " --preset ctms --controller " + row[2] + " --set plant.pole_mass_kg=" +
                          row[1] + " --set seed=" + row[3] + " --out " + out.string()).code, 0);
    const nlohmann::json m = read_json(out / "metrics.json")["controllers"][row[2]];
    EXPECT_EQ(std::stod(row[peak]), m["max_abs_theta_rad"].get<double>()) << "row " << i;
    EXPECT_EQ(std::stod(row[energy]), m["control_energy"].get<double>()) << "row " << i;
    if (m["settling_time_s"].is_number()) EXPECT_EQ(std::stod(row[settling]), m["settling_time_s"].get<double>()) << "row " << i;
  }
  for (const char* f : {"runs.json", "summary.csv", "resolved_sweep.yaml", "max_abs_theta_rad.png", "pass_rate.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const nlohmann::json j = read_json(dir / "out" / "runs.json");
  EXPECT_EQ(j["runs"].size(), 30u);
  EXPECT_TRUE(j["provenance"].contains("git_revision"));
  // summary.csv: one row per point and controller, then one "all" row per controller.
  const auto summary = csv_rows(slurp(dir / "out" / "summary.csv"));
  EXPECT_EQ(summary.size(), 1u + 15u + 3u);
  EXPECT_EQ(summary.back()[0], "all");
}

TEST(SweepCli, SameBytesForAnyJobsIsolationAndMergedShards) {
  const fs::path dir = tmp_dir("sweep_shards");
  const std::string sweep = write_file(
      dir / "s.yaml", "base_scenario: " + kScenario +
                          "\npreset: ctms\ncontrollers: [lqr, smc]\nseeds: [3]\n"
                          "axes:\n  sensors.noise_percent: {from: 0, to: 4, num: 3}\n"
                          "  controllers.lqr.R: {from: 0.1, to: 10, num: 2, log: true}\n");
  ASSERT_EQ(run_ipbench("sweep " + sweep + " --jobs 1 --out " + (dir / "a").string()).code, 0);
  ASSERT_EQ(run_ipbench("sweep " + sweep + " --jobs 2 --isolation none --out " + (dir / "b").string()).code, 0);
  for (int k = 1; k <= 3; ++k)
    ASSERT_EQ(run_ipbench("sweep " + sweep + " --shard " + std::to_string(k) + "/3 --out " + (dir / "shards").string()).code, 0);
  const auto m = run_ipbench("merge " + (dir / "shards").string() + " --out " + (dir / "c").string());
  ASSERT_EQ(m.code, 0) << m.out;
  const auto a = file_tree(dir / "a"), b = file_tree(dir / "b"), c = file_tree(dir / "c");
  EXPECT_TRUE(a.count("max_abs_theta_rad_heatmap.png"));
  // runs.json carries provenance: the same code and tree, so the same bytes.
  EXPECT_TRUE(a == b) << "--jobs/--isolation changed the outputs";
  EXPECT_TRUE(a == c) << "merged shards differ from one run";
  // A missing shard is bad input.
  fs::remove(dir / "shards" / "shard-2-of-3.json");
  const auto missing = run_ipbench("merge " + (dir / "shards").string() + " --out " + (dir / "d").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("a shard is missing"), std::string::npos) << missing.out;
}

// The shards record the resolved sweep, which does not depend on how the sweep file's path was written, and where
// the file is: `merge DIR` needs no --sweep, from any folder. Shards of another sweep are refused.
TEST(SweepCli, ShardsRunFromARelativePathMergeWithoutSweepAndOtherSweepsAreRefused) {
  const fs::path dir = tmp_dir("sweep_relative");
  fs::create_directories(dir);
  fs::copy_file(kScenario, dir / "base.yaml", fs::copy_options::overwrite_existing);
  const std::string body = "base_scenario: base.yaml\npreset: ctms\ncontrollers: [lqr]\nseeds: [3]\n"
                           "axes:\n  sensors.noise_percent: [0, 2]\n";
  write_file(dir / "s.yaml", body);
  write_file(dir / "other.yaml", body + "  plant.pole_mass_kg: [0.2]\n");
  const std::string bin = IPBENCH_BIN;
  ASSERT_EQ(run_ipbench("sweep " + (dir / "s.yaml").string() + " --out " + (dir / "whole").string()).code, 0);
  for (int k = 1; k <= 2; ++k) {
    const auto r = ipbench::test::run_command("cd " + dir.string() + " && " + bin + " sweep s.yaml --shard " +
                                              std::to_string(k) + "/2 --out shards");
    ASSERT_EQ(r.code, 0) << r.out;
  }
  const auto m = run_ipbench("merge " + (dir / "shards").string() + " --out " + (dir / "merged").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_TRUE(file_tree(dir / "whole") == file_tree(dir / "merged")) << "merged shards differ from one run";
  ASSERT_EQ(run_ipbench("sweep " + (dir / "other.yaml").string() + " --shard 2/2 --out " + (dir / "other").string()).code, 0);
  fs::copy_file(dir / "other" / "shard-2-of-2.json", dir / "shards" / "shard-2-of-2.json", fs::copy_options::overwrite_existing);
  const auto mixed = run_ipbench("merge " + (dir / "shards").string() + " --out " + (dir / "mixed").string());
  EXPECT_EQ(mixed.code, 2) << mixed.out;
  EXPECT_NE(mixed.out.find("another study"), std::string::npos) << mixed.out;
  EXPECT_FALSE(fs::exists(dir / "mixed"));
}

TEST(SweepCli, LatinHypercubeSamplesFillEveryStratumAndAreSeeded) {
  const fs::path dir = tmp_dir("sweep_lhs");
  const std::string sweep = write_file(
      dir / "lhs.yaml", "base_scenario: " + kScenario +
                            "\npreset: ctms\ncontrollers: [lqr]\nset: [duration_s=2.0]\n"
                            "samples:\n  count: 8\n  seed: 5\n  method: latin_hypercube\n  keys:\n"
                            "    plant.pole_mass_kg: {distribution: uniform, low: 0.1, high: 0.5}\n"
                            "    plant.cart_damping_Nspm: {distribution: loguniform, low: 0.01, high: 1.0}\n"
                            "    plant.cart_mass_kg: {distribution: normal, mean: 0.5, std: 0.02}\n");
  ASSERT_EQ(run_ipbench("sweep " + sweep + " --out " + (dir / "a").string()).code, 0);
  ASSERT_EQ(run_ipbench("sweep " + sweep + " --out " + (dir / "b").string()).code, 0);
  EXPECT_EQ(slurp(dir / "a" / "runs.csv"), slurp(dir / "b" / "runs.csv"));
  const nlohmann::json j = read_json(dir / "a" / "runs.json");
  ASSERT_EQ(j["points"].size(), 8u);
  std::vector<int> mass_strata(8, 0), damping_strata(8, 0);
  for (const auto& p : j["points"]) {
    const double m = p["plant.pole_mass_kg"], b = p["plant.cart_damping_Nspm"];
    ++mass_strata[static_cast<int>((m - 0.1) / 0.4 * 8)];
    ++damping_strata[static_cast<int>(std::log(b / 0.01) / std::log(100.0) * 8)];
  }
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(mass_strata[k], 1) << "stratum " << k;
    EXPECT_EQ(damping_strata[k], 1) << "stratum " << k;
  }
}

TEST(SweepCli, BadSweepFilesAreExit2WithOneLineAndWriteNothing) {
  const fs::path dir = tmp_dir("sweep_bad");
  const std::string head = "base_scenario: " + kScenario + "\ncontrollers: [lqr]\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "axes:\n  plant.pole_mass_kg: {from: 0.1, to: 0.2, num: 0}\n", "bad.yaml:4: axes.plant.pole_mass_kg.num"},
      {head + "axes:\n  plant.pole_mas_kg: [0.1, 0.2]\n", "bad.yaml:4: axes.plant.pole_mas_kg"},
      {head + "axes:\n  plant.pole_mass_kg: [-1, 0.2]\n", "bad.yaml:4: axes.plant.pole_mass_kg"},
      {head + "axis:\n  plant.pole_mass_kg: [0.1]\n", "bad.yaml:3: axis: unknown key"},
      {head + "samples: {count: 4, keys: {plant.pole_mass_kg: {distribution: gamma}}}\n",
       "samples.keys.plant.pole_mass_kg.distribution"},
      {head + "seeds: [1, -2]\n", "bad.yaml:3: seeds"},
      {"controllers: [lqr]\n", "bad.yaml: base_scenario"},
      {"base_scenario: " + kScenario + "\ncontrollers: [nosuch]\n", "unknown controller type 'nosuch'"},
  };
  for (const auto& [text, want] : cases) {
    const std::string file = write_file(dir / "bad.yaml", text);
    fs::remove_all(dir / "out");
    const auto r = run_ipbench("sweep " + file + " --out " + (dir / "out").string());
    EXPECT_EQ(r.code, 2) << text << r.out;
    EXPECT_NE(r.out.find(want), std::string::npos) << "want '" << want << "' in: " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out")) << text;
  }
}

TEST(SweepCli, ResumeAfterKillsFinishesWithTheSameBytesAsAnUninterruptedRun) {
  const fs::path dir = tmp_dir("sweep_resume");
  const std::string sweep = write_file(dir / "r.yaml", "base_scenario: " + kScenario +
                                                           "\npreset: ctms\ncontrollers: [lqr, hinf, kfmpc]\nseeds: [1, 2]\n"
                                                           "axes:\n  plant.pole_mass_kg: {from: 0.1, to: 0.3, num: 4}\n");
  ASSERT_EQ(run_ipbench("sweep " + sweep + " --jobs 2 --out " + (dir / "whole").string()).code, 0);
  // SIGKILL once the journal (beside the output folder) holds a few and then more runs.
  const fs::path killed = dir / "killed", journal = dir / ".killed.resume.jsonl";
  auto run_and_kill_after = [&](int lines) {
    ipbench::test::run_command("bash -c '" + std::string(IPBENCH_BIN) + " sweep " + sweep + " --jobs 2 --resume --out " +
                               killed.string() + " & pid=$!; for i in $(seq 1200); do n=$(cat " + journal.string() +
                               " 2>/dev/null | wc -l); [ \"$n\" -ge " + std::to_string(lines) +
                               " ] && break; sleep 0.02; done; kill -9 $pid; wait $pid'");
  };
  run_and_kill_after(4);
  run_and_kill_after(12);
  ASSERT_TRUE(fs::exists(journal)) << "the kills came too late to test resuming";
  const auto r = run_ipbench("sweep " + sweep + " --jobs 2 --resume --out " + killed.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("done before, resumed"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("(0 done before"), std::string::npos) << r.out;
  EXPECT_TRUE(file_tree(dir / "whole") == file_tree(killed));
  EXPECT_FALSE(fs::exists(journal));  // a finished run leaves no journal
}

TEST(SweepCli, RunsCsvHasTheTabularMetricsInTheDescriptorsOrder) {
  // runs.csv's metric columns and runs.json's metrics come from src/sim/metric_descriptors.hpp: every tabular
  // metric a column, in the table's order; runs.json every metric (and the controller's type).
  const fs::path dir = tmp_dir("sweep_columns");
  const std::string sweep = write_file(dir / "s.yaml", "base_scenario: " + kScenario +
                                                           "\npreset: ctms\ncontrollers: [lqr]\nseeds: [1]\n"
                                                           "axes:\n  plant.pole_mass_kg: [0.1, 0.3]\n");
  const auto r = run_ipbench("sweep " + sweep + " --no-figures --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = csv_rows(slurp(dir / "out" / "runs.csv"));
  ASSERT_EQ(rows.size(), 3u);
  std::vector<std::string> expected{"point", "plant.pole_mass_kg", "controller", "seed"}, names{"type"};
  for (const auto& d : ipbench::sim::metric_descriptors()) {
    if (d.tabular) expected.emplace_back(d.name);
    names.emplace_back(d.name);
  }
  EXPECT_EQ(rows[0], expected);
  // The columns as runs.csv has always had them.
  EXPECT_EQ(std::vector<std::string>(rows[0].begin() + 4, rows[0].begin() + 7),
            (std::vector<std::string>{"max_abs_theta_rad", "settling_time_s", "settled"}));
  EXPECT_EQ(rows[0].back(), "failure_time_s");
  const nlohmann::json j = read_json(dir / "out" / "runs.json");
  std::vector<std::string> keys;
  for (const auto& [k, v] : j["runs"][0]["metrics"].items()) keys.push_back(k);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(keys, names);  // nlohmann's objects keep their keys sorted
}
