// `ipbench sweep` and the merge of its shards: the sweep study (src/sweep) run through the study engine.
#include "commands/sweep.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "engine/controller_runs.hpp"
#include "outputs/output_folder.hpp"
#include "study/study.hpp"

namespace ipbench::commands {
namespace fs = std::filesystem;
using namespace ipbench::sweep;  // this file is the sweep command over that study
using nlohmann::json;

int command_sweep(const SweepOptions& in, std::ostream& log) {
  SweepOptions o = in;
  o.out_dir = default_out(in);
  const SweepPlan plan = make_plan(load_sweep(o.sweep_path));
  if (plan.items.empty()) throw ConfigError(o.sweep_path + ": the sweep has no runs");
  check_plan(plan, o.plugins, o.isolation);
  const study::Shard shard{o.shard_index, o.shard_count};
  // Outputs are checked, locked and staged before any run.
  std::unique_ptr<outputs::OutputFile> shard_file;
  std::unique_ptr<outputs::OutputFolder> folder;
  study::RunOptions ro;
  ro.shard = shard;
  ro.resume = o.resume;
  if (shard.active()) {
    shard_file = std::make_unique<outputs::OutputFile>((fs::path(o.out_dir) / shard.file_name()).string());
    ro.journal = fs::path(o.out_dir) / fmt::format(".sweep.resume-shard-{}-of-{}.jsonl", shard.index, shard.count);
  } else {
    folder = std::make_unique<outputs::OutputFolder>(o.out_dir, "runs.json");
    const fs::path out = fs::absolute(o.out_dir).lexically_normal();
    ro.journal = out.parent_path() / ("." + out.filename().string() + ".resume.jsonl");
  }
  ro.work = {.jobs = o.jobs, .unit = "runs", .progress = &log};
  ro.isolation = engine::isolation_for(sim::load_scenario(plan.spec.base_scenario, item_overrides(plan, plan.items.front())),
                                       o.isolation);
  const study::StudyKey key = study_key(plan, o);
  study::check_resume(key, ro);
  const std::vector<std::string> ids = item_ids(plan);
  std::size_t in_shard = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) in_shard += shard.holds(i);
  log << fmt::format("sweep: {} points x {} controllers x {} seeds = {} runs, {} in this {}, {} workers ({} isolation)\n",
                     plan.points.size(), plan.spec.controllers.size(), plan.spec.seeds.size(), plan.items.size(),
                     in_shard, shard.active() ? "shard" : "run", engine::resolve_jobs(o.jobs),
                     engine::isolation_name(o.isolation));
  study::RunSummary summary;
  const study::Records results = study::run_study(
      key, ids, [&](std::size_t i) { return run_item(plan, plan.items[i], o.plugins); }, ro, &summary);
  if (o.resume) log << fmt::format("sweep: {} runs done before, resumed\n", summary.resumed);
  const bool faults = any_fault(results, log);
  if (shard_file) {
    shard_file->write(study::shard_document(key, shard, results));
    shard_file->commit();
    log << "wrote " << shard_file->final_path() << "\n";
  } else {
    write_outputs(plan, results, o, *folder, log);
  }
  study::finish_journal(ro.journal);
  return faults ? 1 : 0;
}

int merge_sweep(const study::MergedShards& shards, const std::string& sweep_path, const SweepOptions& in,
                std::ostream& log) {
  study::check_kind(shards, "sweep");
  SweepOptions o = in;
  o.sweep_path = sweep_path.empty() ? shards.source.value("sweep_file", std::string()) : sweep_path;
  const std::vector<std::string> plugins = shards.overrides.at("plugins").get<std::vector<std::string>>();
  if (!o.plugins.empty() && o.plugins != plugins)
    throw ConfigError("merge: --plugin " + json(o.plugins).dump() + " differs from the shards' " + json(plugins).dump());
  o.plugins = plugins;
  o.figures = shards.overrides.at("figures").get<bool>();
  o.out_dir = default_out(o);
  const SweepPlan plan = make_plan(load_sweep(o.sweep_path));
  if (plan.spec.resolved_yaml != shards.spec.get<std::string>())
    throw ConfigError(o.sweep_path + ": this sweep file is not the one the shards ran (its resolved sweep differs)");
  study::check_plugins(shards, study_key(plan, o).plugins);
  study::check_complete(item_ids(plan), shards.records);
  outputs::OutputFolder folder(o.out_dir, "runs.json");
  log << fmt::format("merge: {} runs from {} shard files\n", shards.records.size(), shards.files.size());
  const bool faults = any_fault(shards.records, log);
  write_outputs(plan, shards.records, o, folder, log);
  return faults ? 1 : 0;
}

}  // namespace ipbench::commands
