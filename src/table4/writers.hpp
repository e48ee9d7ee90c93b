#pragma once
// Writes one preset's Table 4 folder: table4.md/.csv/.json, the resolved scenario and spec, provenance, step
// timings and the figures.
#include <nlohmann/json.hpp>

#include <map>
#include <ostream>
#include <string>

#include "outputs/output_folder.hpp"
#include "table4/plan.hpp"
#include "table4/rows.hpp"

namespace ipbench::table4 {

/// What the writer of one preset needs; results and timing are keyed by item id.
struct PresetOutput {
  const Table4Plan& plan;
  const Table4Runner& runner;   ///< for the resolved controller blocks and the figures' runs
  std::string preset;
  const std::map<std::string, nlohmann::json>& results;
  const std::map<std::string, double>& timing;
  const PaperValues& paper;
  outputs::OutputFolder& out;       ///< the preset's folder, committed here when every file is written
  bool figures = true;
  /// Controller -> its resolved block, as configured in its worker (null: its configure() failed there).
  const std::map<std::string, YAML::Node>& resolved_blocks;
  engine::Isolation isolation = engine::Isolation::process;  ///< for the figures' runs and designs
  int jobs = 0;
};

/// Writes every file of the preset into out.out and commits it (the folder is replaced as a unit).
void write_preset(const PresetOutput& out, std::ostream& log);

}  // namespace ipbench::table4
