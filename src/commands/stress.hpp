#pragma once
// `ipbench stress` (docs/stress.md): the stress study run through the study engine, round by round as the ladder
// rule asks, and the merge of its shards.
#include <ostream>

#include "stress/stress.hpp"
#include "study/study.hpp"

namespace ipbench::commands {

/// `ipbench stress`: runs the ladders (or the ladders of one shard) and writes the outputs (or DIR/shard-K-of-N.json).
/// Exit code 0, or 1 when a run failed by its controller's own fault.
int command_stress(const stress::StressOptions& options, std::ostream& log);

/// `ipbench merge` of stress shards: the outputs of a single run. Exit code as command_stress.
int merge_stress(const study::MergedShards& shards, const stress::StressOptions& options, std::ostream& log);

}  // namespace ipbench::commands
