#pragma once
// `ipbench sweep`: any question over scenario keys. A sweep file names a base scenario, axes (grids, ranges) and
// random or Latin-hypercube samples over any scenario key (plant parameters, noise, controller keys), controllers
// and seeds. Every (point, controller, seed) is one work item run on its own, so results depend only on the item:
// any --jobs, --shard and merge give the same bytes. docs/sweep.md.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/process_pool.hpp"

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

/// `ipbench sweep`: runs the items (or one shard of them) and writes runs.csv, runs.json, summary.csv, the
/// resolved sweep and the plots (or DIR/shard-K-of-N.json). Exit code 0, or 1 when a run failed.
int command_sweep(const SweepOptions& options, std::ostream& log);

/// True when dir holds shard files written by `ipbench sweep --shard`.
bool holds_sweep_shards(const std::string& dir);

/// `ipbench merge` of sweep shards: the outputs of a single run. `sweep_path` overrides the sweep file the
/// shards recorded. Exit code as command_sweep.
int command_merge_sweep(const std::vector<std::string>& dirs, const std::string& sweep_path, const SweepOptions& options,
                        std::ostream& log);

}  // namespace ipbench::sweep
