// `ipbench stress` and the merge of its shards: the stress study (src/stress) run through the study engine.
#include "commands/stress.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "api/config.hpp"
#include "commands/tuned_inputs.hpp"
#include "engine/controller_runs.hpp"
#include "outputs/output_folder.hpp"
#include "study/record.hpp"

namespace ipbench::commands {
namespace fs = std::filesystem;
using namespace ipbench::stress;  // this file is the stress command over that study
using nlohmann::json;

namespace {

// Ladders (controller, effect) are dealt to shards round-robin; a shard also runs the nominal seeds of every
// controller it holds a ladder of (the same items in every such shard, so the merge sees equal records).
bool holds(const study::Shard& shard, const StressPlan& plan, std::size_t controller, std::size_t effect) {
  return !shard.active() || shard.holds(controller * plan.spec.effects.size() + effect);
}


}  // namespace

int command_stress(const StressOptions& in, std::ostream& log) {
  StressOptions o = in;
  const StressPlan plan = make_plan(o);
  o.out_dir = default_out(plan);
  const std::vector<YAML::Node> blocks = check_plan(plan);
  const study::Shard shard{o.shard_index, o.shard_count};
  std::unique_ptr<outputs::OutputFile> shard_file;
  std::unique_ptr<outputs::OutputFolder> folder;
  study::RunOptions ro;
  if (shard.active()) {
    shard_file = std::make_unique<outputs::OutputFile>((fs::path(o.out_dir) / shard.file_name()).string());
    ro.journal = fs::path(o.out_dir) / fmt::format(".stress.resume-shard-{}-of-{}.jsonl", shard.index, shard.count);
  } else {
    folder = std::make_unique<outputs::OutputFolder>(o.out_dir, "stress.json");
    const fs::path out = fs::absolute(o.out_dir).lexically_normal();
    ro.journal = out.parent_path() / ("." + out.filename().string() + ".resume.jsonl");
  }
  ro.work = {.jobs = o.jobs, .unit = "runs", .progress = nullptr};
  ro.isolation = engine::isolation_for(sim::load_scenario(o.scenario_path, [&] {
                                         sim::ScenarioOverrides ov;
                                         ov.preset = o.preset;
                                         ov.set = o.sets;
                                         ov.require_controllers = false;
                                         return ov;
                                       }()),
                                       o.isolation);
  // A shard is named by its journal and shard file; the items it runs are chosen here, by ladder (not by run_study).
  study::StudyKey key = study_key(plan);
  key.pin();  // one identity for every round, even if the source tree changes while the study runs
  ro.resume = o.resume;
  study::check_resume(key, ro);
  log << fmt::format("stress: {} on {}: {} controllers x {} effects, {} seeds a level (pass: {} of them), {} workers ({} "
                     "isolation){}\n",
                     plan.scenario_name, plan.preset, plan.controllers.size(), plan.spec.effects.size(), plan.spec.seed_count,
                     plan.spec.pass_need(), engine::resolve_jobs(o.jobs), engine::isolation_name(o.isolation),
                     shard.active() ? fmt::format(", shard {} of {}", shard.index, shard.count) : "");
  auto only = [&](std::size_t c, std::size_t e) { return holds(shard, plan, c, e); };
  study::Records records;
  std::size_t resumed = 0;
  for (int round = 1;; ++round) {
    const Conclusions c = conclude(plan, records, only);
    if (c.requests.empty()) break;
    std::vector<std::string> ids;
    for (const Item& it : c.requests) ids.push_back(plan.id(it));
    study::RunSummary summary;
    const study::Records got = study::run_study(
        key, ids, [&](std::size_t i) { return run_item(plan, c.requests[i]); }, ro, &summary);
    resumed += summary.resumed;
    ro.resume = true;  // the next rounds append to this round's journal
    for (const auto& [id, r] : got) records[id] = r;
    log << fmt::format("stress: round {}: {} runs ({} resumed), {} in all\n", round, ids.size(), summary.resumed, records.size());
  }
  const bool faults = study::report_faults(records, "stress", log);
  if (shard_file) {
    shard_file->write(study::shard_document(key, shard, records));
    shard_file->commit();
    log << "wrote " << shard_file->final_path() << " (" << records.size() << " runs)\n";
  } else {
    const Conclusions c = conclude(plan, records);
    write_outputs(plan, records, c, blocks, *folder, log);
  }
  study::finish_journal(ro.journal);
  return faults ? 1 : 0;
}

int merge_stress(const study::MergedShards& shards, const StressOptions& in, std::ostream& log) {
  study::check_kind(shards, "stress");
  StressOptions o = in;
  const json& src = shards.source;
  const json& ov = shards.overrides;
  o.scenario_path = src.value("scenario_file", std::string());
  o.spec_path = src.value("spec_file", std::string());
  o.tuned_dir = src.value("tuned_dir", std::string());
  if (!src.value("preset", std::string()).empty()) o.preset = src.value("preset", std::string());
  o.seeds = src.value("seeds", 0);
  o.controllers = ov.at("controllers").get<std::vector<std::string>>();
  o.sets = ov.at("set").get<std::vector<std::string>>();
  const std::vector<std::string> plugins = ov.at("plugins").get<std::vector<std::string>>();
  if (!o.plugins.empty() && o.plugins != plugins)
    throw ConfigError("merge: --plugin " + json(o.plugins).dump() + " differs from the shards' " + json(plugins).dump());
  o.plugins = plugins;
  o.figures = ov.at("figures").get<bool>();
  if (!o.tuned_dir.empty()) o.tuned = std::make_shared<const sim::TunedBlocks>(load_tuned_blocks(o.tuned_dir));
  const StressPlan plan = make_plan(o);
  study::StudyKey key = study_key(plan);
  if (key.spec != shards.spec)
    throw ConfigError(o.scenario_path + ": the stress spec or base scenario is not the one the shards ran (its resolved form differs)");
  study::check_plugins(shards, key.plugins);
  const Conclusions c = conclude(plan, shards.records);
  if (!c.requests.empty())
    throw ConfigError("merge: missing result for item " + plan.id(c.requests.front()) + " (a shard is missing)");
  const std::vector<YAML::Node> blocks = check_plan(plan);
  o.out_dir = default_out(plan);
  outputs::OutputFolder folder(o.out_dir, "stress.json");
  log << fmt::format("merge: {} runs from {} shard files\n", shards.records.size(), shards.files.size());
  const bool faults = study::report_faults(shards.records, "stress", log);
  write_outputs(plan, shards.records, c, blocks, folder, log);
  return faults ? 1 : 0;
}

}  // namespace ipbench::commands
