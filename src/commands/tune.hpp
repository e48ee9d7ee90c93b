#pragma once
// `ipbench tune` (docs/tuning.md): the tuning study run through the study engine, and the merge of its shards.
#include <ostream>

#include "study/study.hpp"
#include "tune/tune.hpp"

namespace ipbench::commands {

/// `ipbench tune`: returns the exit code (0; 1 when a controller's tuning failed in its worker). With a shard,
/// writes only that shard's optimizer runs to DIR/shard-K-of-N.json.
int command_tune(const tune::TuneOptions& options, std::ostream& log);

/// `ipbench merge` of tune shards (each holds some optimizer runs): runs the test seeds and writes the outputs of
/// an unsharded `ipbench tune` with the options the shards recorded. Exit code as command_tune.
int merge_tune(const study::MergedShards& shards, const tune::TuneOptions& options, std::ostream& log);

}  // namespace ipbench::commands
