#pragma once
// `ipbench sweep`: any question over scenario keys. A sweep file names a base scenario, axes (grids, ranges) and
// random or Latin-hypercube samples over any scenario key (plant parameters, noise, controller keys), controllers
// and seeds. Every (point, controller, seed) is one work item run on its own, so results depend only on the item:
// any --jobs, --shard and merge give the same bytes. docs/sweep.md.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/process_pool.hpp"
#include "outputs/output_folder.hpp"
#include "sim/scenario.hpp"
#include "study/study.hpp"

namespace ipbench::sweep {

/// One swept key and its values, as --set text (what `ipbench run --set KEY=VALUE` takes).
struct Axis {
  std::string key;
  int line = 0;  ///< where the sweep file declares it
  std::vector<std::string> values;
  std::vector<double> numeric;  ///< the values as numbers (NaN for a value that is not one)
};

/// One distribution of a sampled key.
struct SampledKey {
  std::string key;
  int line = 0;
  std::string distribution;  ///< uniform, loguniform or normal
  double low = 0.0, high = 1.0, mean = 0.0, std = 1.0;
};

/// A parsed and checked sweep file.
struct SweepSpec {
  std::string file;           ///< the sweep file as given
  std::string base_scenario;  ///< resolved path
  std::optional<std::string> preset;
  std::vector<std::string> controllers;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> sets;  ///< applied to every run before the swept values
  std::vector<Axis> axes;         ///< grids and ranges, in file order (the first varies slowest)
  int sample_count = 0;           ///< random / Latin-hypercube points (0: none)
  std::uint64_t sample_seed = 1;
  std::string sample_method = "random";  ///< random or latin_hypercube
  std::vector<SampledKey> sampled;
  std::vector<std::string> summary_metrics;
  std::vector<double> quantiles;
  std::string plot_metric;
  std::string resolved_yaml;  ///< the sweep with every default filled in
};

/// Reads a sweep file (defaults: src/sweep/default.yaml, embedded). Throws ConfigError "FILE:LINE: KEY: ...".
SweepSpec load_sweep(const std::string& path);

/// One point of the sweep: a value per swept key (axes, then sampled keys).
struct Point {
  std::vector<std::string> values;
  std::vector<double> numeric;
};

/// The points, items and column keys of a sweep.
struct SweepPlan {
  SweepSpec spec;
  std::vector<std::string> keys;  ///< swept keys: axes, then sampled keys
  std::vector<Point> points;
  struct Item {
    std::size_t point = 0;
    std::string controller;
    std::uint64_t seed = 0;
    std::string id() const;  ///< "POINT/CONTROLLER/SEED"
  };
  std::vector<Item> items;  ///< point-major, then controller, then seed
};

/// Expands the spec into points (grid product x samples) and items.
SweepPlan make_plan(SweepSpec spec);

/// The --set list of one item: the spec's sets, the point's values, the seed.
std::vector<std::string> item_sets(const SweepPlan& plan, const SweepPlan::Item& item);

struct SweepOptions {
  std::string sweep_path;
  std::string out_dir;  ///< default results/sweeps/<sweep file stem>
  int jobs = 0;
  int shard_index = 0;  ///< 1-based K of --shard K/N; 0 = no sharding
  int shard_count = 0;
  bool resume = false;
  std::vector<std::string> plugins;
  engine::Isolation isolation = engine::Isolation::process;
  bool figures = true;
};

/// The overrides of one item (preset, the item's --set list).
sim::ScenarioOverrides item_overrides(const SweepPlan& plan, const SweepPlan::Item& item);
/// One item: the scenario with the item's overrides, its controller run, the metrics as metrics.json writes them.
nlohmann::json run_item(const SweepPlan& plan, const SweepPlan::Item& item, const std::vector<std::string>& plugins);
/// Checks every key, value and controller before anything runs (ConfigError "FILE:LINE: KEY: ..."); controllers are
/// configured in workers, so a plugin that crashes in configure() costs its runs, not the caller.
void check_plan(const SweepPlan& plan, const std::vector<std::string>& plugins, engine::Isolation isolation);
/// Writes runs.csv, runs.json, summary.csv, the resolved sweep and the plots into folder and commits it.
void write_outputs(const SweepPlan& plan, const std::map<std::string, nlohmann::json>& results, const SweepOptions& options,
                   outputs::OutputFolder& folder, std::ostream& log);
/// results/sweeps/<sweep file stem> unless options.out_dir says otherwise.
std::string default_out(const SweepOptions& options);
/// One log line about the runs their controller failed; true when there were any.
bool any_fault(const std::map<std::string, nlohmann::json>& results, std::ostream& log);
/// What decides a sweep's results (the resolved sweep, the plugins) and where its file is.
study::StudyKey study_key(const SweepPlan& plan, const SweepOptions& options);

/// The plugin controllers the sweep's points can use (its base scenario's `plugins:` and `plugins`), as
/// host::plugin_fingerprints() gives them.
nlohmann::json plugin_fingerprints(const SweepPlan& plan, const std::vector<std::string>& plugins);
/// The item ids in plan order.
std::vector<std::string> item_ids(const SweepPlan& plan);

}  // namespace ipbench::sweep
