#pragma once
// `ipbench sweep` (docs/sweep.md): the sweep study run through the study engine, and the merge of its shards.
#include <ostream>
#include <string>

#include "study/study.hpp"
#include "sweep/sweep.hpp"

namespace ipbench::commands {

/// `ipbench sweep`: runs the items (or one shard of them) and writes runs.csv, runs.json, summary.csv, the
/// resolved sweep and the plots (or DIR/shard-K-of-N.json). Exit code 0, or 1 when a run failed.
int command_sweep(const sweep::SweepOptions& options, std::ostream& log);

/// `ipbench merge` of sweep shards (read and checked by study::read_shards): the outputs of a single run.
/// `sweep_path` overrides the sweep file the shards recorded. Exit code as command_sweep.
int merge_sweep(const study::MergedShards& shards, const std::string& sweep_path, const sweep::SweepOptions& options,
                std::ostream& log);

}  // namespace ipbench::commands
