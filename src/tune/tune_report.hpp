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
  double front_cost = 0.0;  ///< state cost + penalty, tuning episodes
  double effort = 0.0;      ///< energy or max |u|, tuning episodes
  TestSummary test;
};

/// A candidate picked for the front table at one effort level, by a metric on the tuning seeds.
struct LevelPick {
  std::vector<double> values;
  double effort = 0.0;       ///< on the tuning seeds
  double tuning_value = 0.0; ///< the metric it was picked by (peak [rad] or settling [s]), tuning seeds
  TestSummary test;
};
/// For one effort level: among every candidate of the controller that failed no tuning episode and stayed within
/// the level, the one of smallest peak and the one of shortest settling (all tuning episodes settled).
struct LevelPicks {
  double level = 0.0;
  std::optional<LevelPick> best_peak, best_settling;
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
  std::vector<LevelPicks> levels;                ///< per front level (front runs only)
  TestSummary default_test;
  YAML::Node tuned_block;
};

/// Best candidate, history and front of r from its candidate logs.
void summarize(ControllerTuning& r, const TuningSpec& spec);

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
