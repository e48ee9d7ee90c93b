#pragma once
// `ipbench merge`: shard files of any study combined into the outputs of one run. The kind the shards recorded
// decides which study merges them, not the files' names or shapes.
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/process_pool.hpp"

namespace ipbench::commands {

struct MergeOptions {
  std::vector<std::string> dirs;     ///< folders holding shard-K-of-N.json files
  std::string out_dir;               ///< "" = the study's default (results/table4, results/sweeps/<name>, ...)
  std::string spec_path;             ///< table4: the spec file where it is not at the recorded path
  std::string sweep_path;            ///< sweep: the sweep file where it is not at the recorded path
  std::vector<std::string> sets;     ///< must repeat what the shards recorded, when given
  std::vector<std::string> plugins;  ///< must repeat what the shards recorded, when given
  std::optional<bool> figures;      ///< must repeat what the shards recorded, when given
  engine::Isolation isolation = engine::Isolation::process;
  std::ostream* progress = nullptr;
};

/// Reads and checks the shards (study::read_shards: one study, complete) and writes that study's outputs.
/// Returns the exit code of the study's command (0, or 1 when some of its runs failed by their controller).
int command_merge(const MergeOptions& options, std::ostream& log);

}  // namespace ipbench::commands
