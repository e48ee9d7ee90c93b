#include "commands/merge.hpp"

#include "api/config.hpp"
#include "commands/stress.hpp"
#include "commands/sweep.hpp"
#include "commands/table4.hpp"
#include "commands/tune.hpp"
#include "study/study.hpp"

namespace ipbench::commands {

int command_merge(const MergeOptions& o, std::ostream& log) {
  const study::MergedShards shards = study::read_shards(o.dirs);
  if (o.figures && shards.overrides.contains("figures") && shards.overrides.at("figures").get<bool>() != *o.figures)
    throw ConfigError("merge: --no-figures where the shards ran with figures (leave it out: the shards recorded it)");
  if (shards.kind == "sweep") {
    sweep::SweepOptions s;
    s.plugins = o.plugins;
    s.isolation = o.isolation;
    s.out_dir = o.out_dir;
    return merge_sweep(shards, o.sweep_path, s, log);
  }
  if (shards.kind == "stress") {
    stress::StressOptions s;
    s.plugins = o.plugins;
    s.isolation = o.isolation;
    s.out_dir = o.out_dir;
    return merge_stress(shards, s, log);
  }
  if (shards.kind == "tune") {
    tune::TuneOptions t;
    t.plugins = o.plugins;
    t.isolation = o.isolation;
    t.out_dir = o.out_dir;
    t.progress = o.progress;
    return merge_tune(shards, t, log);
  }
  if (shards.kind == "table4") {
    Table4Options t;
    t.plugins = o.plugins;
    t.sets = o.sets;
    t.spec_path = o.spec_path;
    t.isolation = o.isolation;
    if (!o.out_dir.empty()) t.out_dir = o.out_dir;
    return merge_table4(shards, t, log);
  }
  throw ConfigError(shards.files.front().string() + ": a shard of kind '" + shards.kind +
                    "', which this ipbench cannot merge (expected table4, sweep, tune or stress)");
}

}  // namespace ipbench::commands
