// `ipbench tune` end to end: a small budget improves on the defaults on the tuning seeds, the outputs are
// byte-identical for any --jobs and isolation mode, `run --tuned` reproduces the reported test-seed numbers, the front
// is non-dominated, a crashing plugin costs only its own tuning, and bad input is exit 2 with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "run_binary.hpp"

namespace fs = std::filesystem;
using ipbench::test::read_json;
using ipbench::test::run_ipbench;
using ipbench::test::slurp;
using ipbench::test::file_tree;
using ipbench::test::tmp_dir;

namespace {

const std::string kScenario = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";
// The smallest budget: 2 generations of 12 candidates on the 2 default tuning seeds.
std::string tune_args(const std::string& out, const std::string& extra) {
  const std::string budget = extra.find("--budget") == std::string::npos ? " --budget 48" : "";
  return "tune " + kScenario + " --preset ctms" + budget + " --out " + out + " " + extra;
}

}  // namespace

TEST(TuneCli, ImprovesOnTheDefaultsAndRunTunedReproducesTheTestSeeds) {
  const fs::path out = tmp_dir("tune_lqr_pid");
  const auto r = run_ipbench(tune_args(out.string(), "--controller lqr --controller pid --jobs 2"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"tuning.json", "tuned.md", "tuned.csv", "convergence.png", "lqr.yaml", "pid.yaml",
                        "resolved_scenario.yaml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const nlohmann::json j = read_json(out / "tuning.json");
  EXPECT_EQ(j["episodes_used_per_controller"], 48);
  for (const char* c : {"lqr", "pid"}) {
    const nlohmann::json& t = j["controllers"][c];
    const auto history = t["best_cost_after_episode"].get<std::vector<double>>();
    ASSERT_EQ(history.size(), 48u) << c;  // every episode counted, the same number for both
    EXPECT_EQ(history.front(), t["default"]["tuning_cost"].get<double>()) << c;  // the defaults come first
    for (std::size_t i = 1; i < history.size(); ++i) EXPECT_LE(history[i], history[i - 1]) << c;
    EXPECT_LE(t["tuned"]["tuning_cost"].get<double>(), t["default"]["tuning_cost"].get<double>()) << c;
    EXPECT_EQ(t["tuned"]["tuning_cost"].get<double>(), history.back()) << c;
    EXPECT_EQ(t["tuned"]["test"]["episodes"], 8) << c;
  }
  // The reported test-seed numbers are what `run --tuned` gives on that seed.
  const nlohmann::json& lqr_test = j["controllers"]["lqr"]["tuned"]["test"]["per_seed"][0];
  const fs::path run_out = tmp_dir("tune_run_tuned");
  const auto run = run_ipbench("run " + kScenario + " --preset ctms --controller lqr --tuned " + out.string() +
                               " --set seed=" + std::to_string(lqr_test["seed"].get<int>()) + " --out " + run_out.string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json m = read_json(run_out / "metrics.json");
  EXPECT_EQ(m["tuned_from"], out.string());
  EXPECT_EQ(m["controllers"]["lqr"]["max_abs_theta_rad"].get<double>(), lqr_test["max_abs_theta_rad"].get<double>());
  EXPECT_EQ(m["controllers"]["lqr"]["control_energy"].get<double>(), lqr_test["control_energy"].get<double>());
  // A block tuned for ctms is refused on the paper preset: one line, exit 2.
  const auto wrong = run_ipbench("run " + kScenario + " --preset paper --controller lqr --tuned " + out.string() +
                                 " --out " + tmp_dir("tune_wrong_preset").string());
  EXPECT_EQ(wrong.code, 2) << wrong.out;
  EXPECT_NE(wrong.out.find("tuned for plant preset 'ctms', this scenario runs preset 'paper'"), std::string::npos) << wrong.out;
  EXPECT_EQ(std::count(wrong.out.begin(), wrong.out.end(), '\n'), 1) << wrong.out;
}

#ifndef IPBENCH_SANITIZED  // the same runs three times over: long under the sanitizers, and nothing they would add
TEST(TuneCli, ByteIdenticalForAnyJobsAndIsolation) {
  const fs::path a = tmp_dir("tune_det_a"), b = tmp_dir("tune_det_b"), c = tmp_dir("tune_det_c");
  // Two restarts and the front, on fsmc (its conjugate pole pair exercises `also`), with few test evaluations.
  const std::string what = "--controller fsmc --front --set tuning.restarts=2 --budget 96 --set tuning.test_seeds=[7,8] "
                           "--set tuning.front.max_points=4 --set tuning.front.population=12 "
                           "--set tuning.front.finalists=3 --set tuning.validation_seeds=[5,6]";
  ASSERT_EQ(run_ipbench(tune_args(a.string(), what + " --jobs 1")).code, 0);
  ASSERT_EQ(run_ipbench(tune_args(b.string(), what + " --jobs 2")).code, 0);
  ASSERT_EQ(run_ipbench(tune_args(c.string(), what + " --jobs 2 --isolation none")).code, 0);
  const auto ta = file_tree(a), tb = file_tree(b), tc = file_tree(c);
  EXPECT_GE(ta.size(), 9u);
  EXPECT_TRUE(ta == tb) << "--jobs 1 and --jobs 2 differ";
  EXPECT_TRUE(ta == tc) << "process and thread isolation differ";
  // Three shards of the optimizer runs, merged (the merge runs the test seeds): the same bytes again.
  const fs::path shards = tmp_dir("tune_det_shards"), d = tmp_dir("tune_det_d");
  for (int k = 1; k <= 3; ++k)
    ASSERT_EQ(run_ipbench(tune_args(shards.string(), what + " --shard " + std::to_string(k) + "/3")).code, 0);
  const auto m = run_ipbench("merge " + shards.string() + " --out " + d.string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_TRUE(ta == file_tree(d)) << "merged tune shards differ from one run";
  // A shard of another --set is refused: exit 2, one line, nothing written.
  const fs::path other = tmp_dir("tune_det_other"), none = tmp_dir("tune_det_none");
  fs::remove_all(none);
  ASSERT_EQ(run_ipbench(tune_args(other.string(), what + " --set control.u_max=40 --shard 3/3")).code, 0);
  fs::copy_file(other / "shard-3-of-3.json", shards / "shard-3-of-3.json", fs::copy_options::overwrite_existing);
  const auto mixed = run_ipbench("merge " + shards.string() + " --out " + none.string());
  EXPECT_EQ(mixed.code, 2) << mixed.out;
  EXPECT_EQ(std::count(mixed.out.begin(), mixed.out.end(), '\n'), 1) << mixed.out;
  EXPECT_NE(mixed.out.find("another study"), std::string::npos) << mixed.out;
  EXPECT_FALSE(fs::exists(none));
}
#endif

#ifndef IPBENCH_SANITIZED  // a second optimizer and twice the episodes: the sanitizers see the same code above
TEST(TuneCli, FrontPointsAreNonDominatedAndThePicksAreTheValidationBestWithinEachLevel) {
  const fs::path out = tmp_dir("tune_front");
  // The front's smallest budget: 2 generations of 48 on the 2 tuning seeds.
  const auto r = run_ipbench(tune_args(out.string(), "--controller lqr --front --set tuning.front.finalists=6 "
                                                     "--set tuning.front.budget_episodes=192"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(out / "front.png"));
  EXPECT_TRUE(fs::exists(out / "front.md"));
  const nlohmann::json j = read_json(out / "tuning.json");
  const nlohmann::json& lqr = j["controllers"]["lqr"];
  const nlohmann::json& f = lqr["front"];
  ASSERT_GE(f.size(), 2u);
  // Non-dominated in (settling, peak, energy) on the tuning seeds.
  auto objectives = [](const nlohmann::json& p) {
    return std::vector<double>{p["tuning_objectives"]["settling"].get<double>(), p["tuning_objectives"]["peak"].get<double>(),
                               p["tuning_effort"].get<double>()};
  };
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (i == k) continue;
      const auto a = objectives(f[i]), b = objectives(f[k]);
      bool all_le = true, one_lt = false;
      for (int m = 0; m < 3; ++m) {
        all_le = all_le && b[m] <= a[m];
        one_lt = one_lt || b[m] < a[m];
      }
      EXPECT_FALSE(all_le && one_lt) << "point " << k << " dominates point " << i;
    }
  for (std::size_t i = 1; i < f.size(); ++i)
    EXPECT_LE(f[i - 1]["tuning_effort"].get<double>(), f[i]["tuning_effort"].get<double>());  // sorted by effort
  const std::string csv = slurp(out / "front" / "lqr.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), f.size() + 1);
  // Six finalists ran on the eight validation seeds, counted per controller.
  const nlohmann::json& finalists = lqr["finalists"];
  ASSERT_EQ(finalists.size(), 6u);
  EXPECT_EQ(lqr["validation_episodes_used"], 48);
  EXPECT_EQ(j["validation_seeds"].size(), 8u);
  // Each level's pick is the validation-best finalist within it (peak: the mean; settling: the slowest episode),
  // recomputed here from the finalists' validation summaries; a larger level is never worse on validation.
  double last_peak = INFINITY, last_settling = INFINITY;
  for (const auto& l : lqr["front_levels"]) {
    const double level = l["level"];
    double best_peak = INFINITY, best_settling = INFINITY;
    for (const auto& fi : finalists) {
      const auto& v = fi["validation"];
      if (v["failed"].get<int>() > 0 || v["control_energy"].get<double>() > level) continue;
      best_peak = std::min(best_peak, v["max_abs_theta_rad"].get<double>());
      if (v["settled"] == v["episodes"]) best_settling = std::min(best_settling, v["slowest_settling_time_s"].get<double>());
    }
    if (std::isfinite(best_peak)) {
      ASSERT_TRUE(l["best_peak"].is_object()) << l.dump();
      EXPECT_EQ(l["best_peak"]["validation_value"].get<double>(), best_peak);
      EXPECT_LE(best_peak, last_peak);
      last_peak = best_peak;
      EXPECT_EQ(l["best_peak"]["test"]["episodes"], 8);
    } else {
      EXPECT_TRUE(l["best_peak"].is_null()) << l.dump();
    }
    if (std::isfinite(best_settling)) {
      ASSERT_TRUE(l["best_settling"].is_object()) << l.dump();
      EXPECT_EQ(l["best_settling"]["validation_value"].get<double>(), best_settling);
      EXPECT_LE(best_settling, last_settling);
      last_settling = best_settling;
    }
  }
}

TEST(TuneCli, EachBudgetPointIsWhatThatBudgetAloneChooses) {
  const fs::path curve = tmp_dir("tune_budget_curve"), alone = tmp_dir("tune_budget_alone");
  const auto r = run_ipbench(tune_args(curve.string(), "--controller pid --budget 96 --set tuning.budget_curve=[48,96]"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* file : {"budget.md", "budget.csv", "budget.png"}) EXPECT_TRUE(fs::exists(curve / file)) << file;
  const auto a = run_ipbench(tune_args(alone.string(), "--controller pid --budget 48"));
  ASSERT_EQ(a.code, 0) << a.out;
  const nlohmann::json points = read_json(curve / "tuning.json")["controllers"]["pid"]["budget_curve"];
  const nlohmann::json small = read_json(alone / "tuning.json")["controllers"]["pid"]["tuned"];
  const nlohmann::json big = read_json(curve / "tuning.json")["controllers"]["pid"]["tuned"];
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0]["values"], small["values"]);
  EXPECT_EQ(points[0]["tuning_cost"], small["tuning_cost"]);
  EXPECT_EQ(points[0]["test"]["cost"], small["test"]["cost"]);
  EXPECT_EQ(points[1]["values"], big["values"]);
  EXPECT_LE(points[1]["tuning_cost"].get<double>(), points[0]["tuning_cost"].get<double>());
}

TEST(TuneCli, VariantsMultiplyTheEpisodesAndEachRunsItsOwnScenario) {
  const fs::path out = tmp_dir("tune_variants");
  const auto r = run_ipbench(tune_args(out.string(), "--controller lqr --budget 96 --set tuning.test_seeds=[7] "
                                                     "\"--set=tuning.episodes.variants=[[], [plant.initial_state.theta=0.05]]\""));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = read_json(out / "tuning.json");
  EXPECT_EQ(j["episodes_per_candidate"], 4);  // 2 seeds x 2 variants
  EXPECT_EQ(j["variants"].size(), 2u);
  const nlohmann::json& rows = j["controllers"]["lqr"]["default"]["test"]["per_seed"];
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["variant"], 0);
  EXPECT_EQ(rows[1]["variant"], 1);
  // Starting 0.05 rad off upright peaks at least there; the scenario alone peaks far lower.
  EXPECT_GE(rows[1]["max_abs_theta_rad"].get<double>(), 0.05);
  EXPECT_LT(rows[0]["max_abs_theta_rad"].get<double>(), 0.05);
}
#endif

// Under the sanitizers the dying worker first prints its report (symbolized stacks take seconds), so a 1 s step
// deadline would call the crash a timeout; the same deadline goes to both runs so lqr's outputs stay comparable.
#ifdef IPBENCH_SANITIZED
const std::string kDeadline = " --set control.step_deadline_s=8";
#else
const std::string kDeadline;
#endif

TEST(TuneCli, ACrashingPluginCostsOnlyItsOwnTuning) {
  const fs::path alone = tmp_dir("tune_alone"), beside = tmp_dir("tune_beside");
  ASSERT_EQ(run_ipbench(tune_args(alone.string(), "--controller lqr" + kDeadline)).code, 0);
  const auto r = run_ipbench("--plugin " + std::string(FAULTY_PLUGIN) + " " +
                             tune_args(beside.string(), "--controller lqr --controller faulty --set "
                                                        "controllers.faulty.fault=segfault" + kDeadline));
  EXPECT_EQ(r.code, 1) << r.out;
  const nlohmann::json j = read_json(beside / "tuning.json");
  const auto failures = j["controllers"]["faulty"]["failures"];
  ASSERT_EQ(failures.size(), 1u) << j["controllers"]["faulty"].dump();
  EXPECT_NE(failures[0].get<std::string>().find("controller_crashed"), std::string::npos) << failures;
  EXPECT_FALSE(j["controllers"]["faulty"].contains("tuned"));
  EXPECT_FALSE(fs::exists(beside / "faulty.yaml"));
  EXPECT_EQ(slurp(beside / "lqr.yaml"), slurp(alone / "lqr.yaml"));
  EXPECT_EQ(j["controllers"]["lqr"], read_json(alone / "tuning.json")["controllers"]["lqr"]);
}

TEST(TuneCli, BadInputIsExit2AndWritesNothing) {
  const fs::path out = tmp_dir("tune_bad");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--controller lqr --set tuning.population=10", "tuning.population: expected a multiple of 4"},
      {"--controller lqr --set tuning.test_seeds=[1001]", "tuning.test_seeds: expected seeds disjoint"},
      {"--controller lqr --set tuning.validation_seeds=[2001]", "tuning.validation_seeds: expected seeds disjoint"},
      {"--controller lqr --set tuning.budget_curve=[960]", "tuning.budget_curve: expected budgets up to"},
      {"--controller lqr --set tuning.front.objectives=[speed]", "tuning.front.objectives"},
      {"--controller lqr \"--set=tuning.episodes.variants=[[plant.no_such_key=1]]\"", "plant.no_such_key"},
      {"--controller lqr --budget 10", "tuning.budget_episodes: expected at least 2 generations"},
      {"--controller nosuch", "unknown controller type 'nosuch'"},
  };
  for (const auto& [args, want] : cases) {
    const auto r = run_ipbench(tune_args(out.string(), args));
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(want), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

TEST(TuneCli, MonteCarloPlantsMultiplyTheEpisodesAndTheTestsUseOtherPlants) {
  const fs::path out = tmp_dir("tune_mc");
  const auto r = run_ipbench(tune_args(out.string(), "--controller lqr --budget 96 --set tuning.episodes.plants=2 "
                                                     "--set tuning.test_seeds=[7]"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = read_json(out / "tuning.json");
  EXPECT_EQ(j["episodes_per_candidate"], 4);  // 2 seeds x 2 plants
  EXPECT_EQ(j["episodes_used_per_controller"], 96);
  EXPECT_EQ(j["controllers"]["lqr"]["best_cost_after_episode"].size(), 96u);
  const nlohmann::json& rows = j["controllers"]["lqr"]["tuned"]["test"]["per_seed"];
  ASSERT_EQ(rows.size(), 2u);  // 1 test seed x 2 test plants
  EXPECT_EQ(rows[0]["plant"], 0);
  EXPECT_EQ(rows[1]["plant"], 1);
  // The two test plants differ, so the same block gives two different runs.
  EXPECT_NE(rows[0]["max_abs_theta_rad"].get<double>(), rows[1]["max_abs_theta_rad"].get<double>());
}
