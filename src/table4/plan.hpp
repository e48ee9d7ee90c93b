#pragma once
// Table 4's work: a deterministic list of items (preset x controller x task x index), each run on its own from
// the preset's prepared experiment, so results depend only on the item and never on --jobs or --shard.
#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

#include "engine/experiment.hpp"
#include "engine/process_pool.hpp"
#include "table4/spec.hpp"

namespace ipbench::table4 {

enum class Task { nominal, noise, pulse, angle, monte_carlo, linear };
/// Stable lowercase name, part of an item's id.
const char* task_name(Task task);

/// One unit of work; `index` is the noise level or the Monte Carlo plant.
struct Item {
  std::string preset;
  std::string controller;
  Task task = Task::nominal;
  int index = 0;
  /// "preset/controller/task/index": the key of its result in shard files.
  std::string id() const;
};

/// The tables and figures of an `ipbench tune` output for one preset, as read by the command layer.
struct TuningTables {
  std::string dir;         ///< the folder named on the command line
  std::string preset_dir;  ///< the folder of this preset (DIR/<preset> or DIR)
  std::string tuned_md, front_md;  ///< front_md "" when the tuning had no front
  std::vector<std::pair<std::string, std::string>> figures;  ///< file name, PNG bytes
};

/// What a table4 run computes: the spec, the controllers in column order and every item.
struct Table4Plan {
  Table4Spec spec;
  engine::Catalog catalog;
  std::vector<std::string> controllers;
  std::vector<std::string> presets;
  std::vector<Item> items;
  std::vector<std::string> sets;  ///< --set assignments on the base scenario (controllers.NAME.KEY ones set blocks)
  /// --tuned: the blocks `ipbench tune` wrote for each preset, and the folder they came from (read by the command).
  std::map<std::string, std::shared_ptr<const sim::TunedBlocks>> tuned;
  std::map<std::string, std::string> tuned_from;
  bool columns_tuned = false;  ///< the columns use tuned blocks (--tuned)
  /// --tuned or --tuning-tables: the equal-budget tables table4.md shows under each preset's table.
  std::map<std::string, TuningTables> tuning_tables;
  /// --stress DIR: each preset's stress.json (`ipbench stress`, DIR/<preset>/), whose breaking points become rows.
  std::map<std::string, nlohmann::json> stress;
  std::map<std::string, std::string> stress_from;
  /// The options of the table4 command line that decide the tables (provenance "command" adds --preset P);
  /// --jobs, --shard, --resume, --out and --isolation are not among them.
  std::vector<std::string> command_options;
};


/// The paper's column order, then the other controllers of the catalog in listing order.
std::vector<std::string> column_order(const engine::Catalog& catalog);

/// Every item of the spec for these presets and the catalog's controllers (only those of `only`, when given, in
/// column order); `sets` are --set assignments on the base scenario. Throws ConfigError for an unknown controller.
Table4Plan make_plan(Table4Spec spec, engine::Catalog catalog, std::vector<std::string> presets,
                     std::vector<std::string> sets = {}, const std::vector<std::string>& only = {});

/// The result of an item whose worker failed (crash, deadline, memory): the item's usual keys with null values,
/// `failed: true` and the worker's failure_reason and failure_detail.
nlohmann::json failed_item_json(const Item& item, const engine::WorkerFailure& failure);

/// Runs items: one prepared experiment per preset (base scenario, plant, design context), shared read-only by
/// the workers; every item configures its own controller instance.
class Table4Runner {
 public:
  Table4Runner(const Table4Plan& plan);
  /// The item's result as JSON (run metrics, bisection result or linear analysis); the nominal run's median
  /// step cost goes to *step_cost_ns when given. Throws ConfigError on bad input.
  nlohmann::json run(const Item& item, double* step_cost_ns = nullptr) const;

  /// The preset's base experiment (no controllers configured).
  const engine::Experiment& preset(const std::string& preset) const { return presets_.at(preset); }
  /// Controller `name` as the base scenario of the preset lists it (its block, with --set applied).
  const sim::ControllerEntry& entry(const std::string& preset, const std::string& name) const;
  /// The base scenario of a preset with --set style overrides.
  sim::Scenario variant(const std::string& preset, std::vector<std::string> sets) const;
  /// Controller `name` designed on the preset's nominal plant, run on `scenario` (and `model` when given).
  sim::RunResult simulate(const std::string& preset, const std::string& name, const sim::Scenario& scenario,
                          const plant::CartPoleModel* model = nullptr) const;

 private:
  // One bisection step with the item's controller, configured once per item (each run resets it).
  bool pulse_ok(const std::string& preset, Controller& controller, double amplitude_N, nlohmann::json* fault) const;
  bool angle_ok(const std::string& preset, Controller& controller, double theta0_rad, nlohmann::json* fault) const;
  nlohmann::json linear_json(const std::string& preset, const std::string& name) const;
  std::vector<std::string> monte_carlo_sets(const std::string& preset, int k) const;

  const Table4Spec& spec_;
  std::vector<std::string> sets_;
  std::map<std::string, engine::Experiment> presets_;
  std::map<std::string, std::map<std::string, sim::ControllerEntry>> entries_;
};

}  // namespace ipbench::table4
