#pragma once
// What other commands read from an `ipbench tune` output folder: the tuned controller blocks (--tuned DIR) and the
// equal-budget tables and figures (--tuning-tables DIR). The command layer reads them, so no study and no layer
// below reads another command's output folder.
#include <map>
#include <optional>
#include <string>

#include "sim/scenario.hpp"
#include "table4/plan.hpp"

namespace ipbench::commands {

/// The `ipbench tune` folder of one preset under DIR: DIR/<preset> when it holds tuning.json, else DIR.
std::string tuned_dir_for(const std::string& dir, const std::string& preset);

/// Reads the tuned blocks of DIR; ConfigError naming DIR when it is not an `ipbench tune` output folder.
sim::TunedBlocks load_tuned_blocks(const std::string& dir);

/// The tuning tables of DIR for one preset (tuned.md, front.md, convergence.png, front.png); nullopt when DIR holds
/// no tuning for that preset.
std::optional<table4::TuningTables> load_tuning_tables(const std::string& dir, const std::string& preset);

/// Fills plan.tuned / plan.tuned_from / plan.tuning_tables for every preset of the plan from --tuned DIR and
/// --tuning-tables DIR ("" = none).
void load_tuned_inputs(table4::Table4Plan& plan, const std::string& tuned_dir, const std::string& tuning_tables_dir);

/// Fills plan.stress / plan.stress_from from --stress DIR: DIR/<preset>/stress.json for each preset that has one;
/// ConfigError naming the file when one is not a stress.json of this ipbench, or its preset or tuning differs.
void load_stress_inputs(table4::Table4Plan& plan, const std::string& stress_dir);

}  // namespace ipbench::commands
