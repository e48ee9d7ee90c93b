#pragma once
// `ipbench stress`: where each controller breaks. Every effect of the spec is a ladder of levels over scenario keys,
// applied to the plant side only (each controller is configured once, on the nominal base scenario); every
// (controller, effect, level, seed) is one work item of the study engine, and the ladder rule (ladder.hpp) decides
// round by round which items run. Outputs: stress.csv (every run), stress.json (every level's verdict, breaking points,
// scores), breaking_points.csv, summary.md,
// a figure per effect and the scores' chart. docs/stress.md.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/process_pool.hpp"
#include "outputs/output_folder.hpp"
#include "sim/scenario.hpp"
#include "stress/ladder.hpp"
#include "stress/spec.hpp"
#include "study/study.hpp"

namespace ipbench::stress {

struct StressOptions {
  std::string scenario_path;
  std::string spec_path;                   ///< --spec ("" = the defaults)
  std::optional<std::string> preset;       ///< --preset (else the base scenario's)
  std::vector<std::string> controllers;    ///< --controller (else the spec's, else the scenario's)
  std::vector<std::string> sets;           ///< --set, applied to every run before the effect's keys
  std::string tuned_dir;                   ///< --tuned DIR as given (the blocks are in `tuned`)
  std::shared_ptr<const sim::TunedBlocks> tuned;
  int seeds = 0;                           ///< --seeds (0: the spec's)
  int jobs = 0;
  int shard_index = 0, shard_count = 0;
  bool resume = false;
  std::string out_dir;                     ///< default results/stress/<scenario>/<preset>[-tuned]
  std::vector<std::string> plugins;
  engine::Isolation isolation = engine::Isolation::process;
  bool figures = true;
};

/// One work item: a controller at one level (or the base scenario) with one seed.
struct Item {
  std::string controller;
  LevelRef at;
  int seed_index = 0;
};

/// A spec expanded for one base scenario and preset: the levels' scenario assignments and the ladders' sides.
struct StressPlan {
  StressOptions options;
  StressSpec spec;
  std::string preset;
  std::string scenario_name;
  std::string input_unit;
  std::vector<std::string> controllers;
  std::vector<double> nominal_levels;                ///< per effect
  std::vector<std::vector<Side>> sides;              ///< per effect
  std::vector<std::vector<double>> base_values;      ///< per effect, per key: the base scenario's value
  std::vector<std::vector<std::string>> base_lists;  ///< per effect, per append: the base's list items as flow YAML, each followed by ", "
  std::string resolved_scenario_yaml;                ///< the base scenario resolved (the study's identity)
  /// failure.max_abs_theta_rad of every run when the success limit is below the base's: a run stops once it failed.
  std::optional<double> stop_theta_rad;

  std::uint64_t seed(int k) const { return spec.first_seed + static_cast<std::uint64_t>(k); }
  /// The level as text ("30", "0.5", a word of the ladder).
  std::string level_text(int effect, double level) const;
  /// The value written into the effect's keys at a level.
  double value_of(int effect, double level) const;
  /// The --set list of a level (the command's --set first), without the seed.
  std::vector<std::string> level_sets(const LevelRef& at) const;
  /// "CONTROLLER/EFFECT/LEVEL/SEED" ("CONTROLLER/nominal/-/SEED" for the base scenario).
  std::string id(const Item& item) const;
};

/// Loads the spec and the base scenario and expands them. Throws ConfigError.
StressPlan make_plan(const StressOptions& options);
/// Loads the scenario of every side's first and last level (and the refinement's ends) without running anything, so a
/// bad key or value is exit 2 before any run; controllers are configured in workers (a crash costs only its runs).
/// Returns the controllers' resolved blocks (null for one whose worker failed).
std::vector<YAML::Node> check_plan(const StressPlan& plan);

/// One item run: the level's scenario and plant, the controller configured on the nominal base; its metrics.
nlohmann::json run_item(const StressPlan& plan, const Item& item);

/// What the records conclude, per controller (in plan order): each effect's side walks and the score. `requests`
/// lists what the ladders still need (empty when every ladder is done); `only` restricts it to ladders a shard holds.
struct Conclusions {
  std::vector<std::vector<std::vector<SideResult>>> walks;  ///< [controller][effect][side]
  std::vector<Score> scores;
  std::vector<Item> requests;
  std::size_t episodes = 0;    ///< items the walks used
  std::size_t full_grid = 0;   ///< items the full grid needs for the same conclusions
};
Conclusions conclude(const StressPlan& plan, const study::Records& records,
                     const std::function<bool(std::size_t controller, std::size_t effect)>& only = {});

/// Whether a run counts as a success under the spec's criterion.
bool success(const StressSpec& spec, const nlohmann::json& record);

/// What decides a stress study's results.
study::StudyKey study_key(const StressPlan& plan);
/// results/stress/<scenario>/<preset> (with --tuned: results/stress_tuned/<scenario>/<preset>), or --out.
std::string default_out(const StressPlan& plan);

/// Writes stress.csv, stress.json, breaking_points.csv, summary.md, resolved_stress.yaml, resolved_scenario.yaml and
/// the figures into folder and commits it.
void write_outputs(const StressPlan& plan, const study::Records& records, const Conclusions& c,
                   const std::vector<YAML::Node>& resolved_blocks, outputs::OutputFolder& folder, std::ostream& log);

}  // namespace ipbench::stress
