#pragma once
// `ipbench table4` and `ipbench merge`: every registered controller on the same plant, forces, noise and seeds, with the paper's
// Table 4 values beside ours, and the paper's figures. Work is a deterministic list of items run by a worker
// pool; results depend only on the items, so --jobs and --shard change nothing in the outputs.
#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

#include "engine/process_pool.hpp"
#include "study/study.hpp"

namespace ipbench::commands {

struct Table4Options {
  std::string spec_path;    ///< relative to the current folder; "" = scenarios/table4.yaml of the data folder
  std::vector<std::string> presets{"paper", "ctms", "ip02"};
  std::string out_dir = "results/table4";
  int jobs = 0;             ///< 0: all cores
  int shard_index = 0;      ///< 1-based K of --shard K/N; 0 = no sharding
  int shard_count = 0;
  std::vector<std::string> plugins;
  bool figures = true;
  std::vector<std::string> sets;         ///< --set KEY=VALUE on the base scenario; controllers.NAME.KEY sets a block
  std::vector<std::string> controllers;  ///< --controller: only these columns (default: every registered one)
  engine::Isolation isolation = engine::Isolation::process;  ///< where controller code runs
  bool resume = false;                   ///< --resume: keep the finished items of an interrupted run
  std::string tuned_dir;                 ///< --tuned DIR: controller blocks written by `ipbench tune` (per preset)
  std::string tuning_tables_dir;         ///< --tuning-tables DIR: show these `ipbench tune` outputs' tables (per preset)
  std::string stress_dir;                ///< --stress DIR: rows from these `ipbench stress` outputs (DIR/<preset>/stress.json)
};

/// Runs the table (or one shard of its work list). Returns the exit code.
int command_table4(const Table4Options& options, std::ostream& log);

/// `ipbench merge` of table4 shards (read and checked by study::read_shards): the tables of a single run, made
/// with the options the shards recorded (options may only repeat them). Returns the exit code.
int merge_table4(const study::MergedShards& shards, const Table4Options& options, std::ostream& log);

}  // namespace ipbench::commands
