#pragma once
// What `ipbench tune` writes: per controller the tuned block (<name>.yaml), tuning.json (objective, seeds, budget,
// best cost after every episode), convergence.png, tuned.md/.csv (test-seed metrics, tuned beside default) and,
// with the front, front/<name>.csv, front.png and front.md (the best at each effort level).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "outputs/output_folder.hpp"
#include "sim/scenario.hpp"
#include "tune/tune.hpp"
#include "tune/tunables.hpp"

namespace ipbench::tune {

/// Test-seed metrics of one block: means over the test seeds (settling over the settled ones).
struct TestSummary {
  int episodes = 0;
  int failed = 0;
  int settled = 0;
  double cost = 0.0;               ///< mean objective on the test seeds
  double max_abs_theta_rad = 0.0;  ///< mean over seeds of the peak
  double settling_time_s = 0.0;    ///< mean over the settled seeds (NaN when none settled)
  double control_energy = 0.0;
  double max_abs_u = 0.0;
  double sd_theta_rad = 0.0;       ///< sample standard deviation over the episodes of the peak (0 for one episode)
  double sd_settling_s = 0.0;      ///< sample standard deviation over the settled episodes of the settling time
  double max_settling_s = 0.0;     ///< the slowest settled episode's settling time (NaN when none settled)
  std::string first_failure;       ///< "seed S: reason" of the first failed seed
  nlohmann::json per_seed;         ///< the raw per-seed rows
};
/// Aggregates test_block() rows; a worker failure object counts as every seed failed.
TestSummary test_summary(const nlohmann::json& rows);

struct BestCandidate {
  std::vector<double> values;
  double cost = 0.0;        ///< on the tuning episodes
  int restart = 0;
  int index = 0;            ///< in its restart's evaluation order (0: the defaults, in restart 0)
  TestSummary test;
};

struct FrontPoint {
  std::vector<double> values;
  std::vector<double> objectives;  ///< the front's objectives (tuning.front.objectives), penalty included, tuning episodes
  double effort = 0.0;      ///< energy or max |u| + penalty, tuning episodes
  TestSummary test;
};

/// A candidate re-run on the validation seeds: the pool the front table's picks are chosen from.
struct Finalist {
  std::vector<double> values;
  double tuning_effort = 0.0;
  double tuning_peak_rad = 0.0;
  double tuning_settling_s = 0.0;  ///< NaN unless every tuning episode settled
  TestSummary validation;
};

/// A candidate picked for the front table at one effort level, by a metric on the validation seeds.
struct LevelPick {
  std::size_t finalist = 0;  ///< index into ControllerTuning::finalists
  std::vector<double> values;
  double validation_effort = 0.0;  ///< mean over the validation episodes
  double validation_value = 0.0;   ///< what it was picked by: mean peak [rad] or slowest settling [s], validation episodes
  TestSummary test;
};
/// For one effort level: among the finalists that failed no validation episode and whose mean validation effort is
/// within the level, the one of smallest mean peak and the one whose slowest validation episode settles first
/// (every validation episode settled). The pools of a larger level hold those of a smaller one, so the picks are monotone on validation.
struct LevelPicks {
  double level = 0.0;
  std::optional<LevelPick> best_peak, best_settling;
};

/// The scalar run's best candidate within a budget (tuning.budget_curve): what `tune --budget B` would have chosen.
struct BudgetPoint {
  int budget = 0;         ///< the budget asked for [episodes]
  int episodes_used = 0;  ///< rounded down to whole generations
  std::vector<double> values;
  double tuning_cost = 0.0;
  TestSummary test;
};

/// Everything known about one controller's tuning.
struct ControllerTuning {
  std::string name, type;
  std::vector<Tunable> tunables;
  std::vector<double> default_values;
  std::vector<nlohmann::json> candidates;        ///< per scalar restart, its candidate log
  std::vector<nlohmann::json> front_candidates;  ///< per front restart
  std::vector<std::string> failures;             ///< restarts whose worker failed
  std::optional<BestCandidate> best;
  double default_cost = 0.0;                     ///< the defaults on the tuning episodes (restart 0, candidate 0)
  std::vector<double> history;                   ///< best cost after every tuning episode (restarts in order)
  std::vector<FrontPoint> front;                 ///< non-dominated front points, by effort
  std::vector<Finalist> finalists;               ///< re-run on the validation seeds (front runs only)
  std::vector<LevelPicks> levels;                ///< per front level (front runs only)
  std::vector<BudgetPoint> budget_points;        ///< per tuning.budget_curve entry
  TestSummary default_test;
  YAML::Node tuned_block;
};

/// Best candidate, history, budget points, front and finalists of r from its candidate logs.
void summarize(ControllerTuning& r, const TuningSpec& spec);
/// The front table's picks of r from its finalists' validation summaries (after summarize()).
void pick_levels(ControllerTuning& r, const TuningSpec& spec);
/// Effort of a summary: energy [N^2 s] or max abs(u).
double summary_effort(const TestSummary& t, const TuningSpec& spec);

struct TuneReportInputs {
  const sim::Scenario& scenario;
  const TuningSpec& spec;
  YAML::Node resolved_scenario;
  std::vector<ControllerTuning> results;
  nlohmann::json provenance;
  const outputs::OutputFolder* out;
};

/// Writes every output file into in.out (not committed).
void write_tune_report(const TuneReportInputs& in);

/// One log line per controller: tuned cost against default, test peak and settling.
std::string tuned_summary_line(const ControllerTuning& r, const std::string& input_unit = "N");

}  // namespace ipbench::tune
