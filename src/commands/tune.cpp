// `ipbench tune` and the merge of its shards: the tuning study (src/tune) run through the study engine. Items are
// the optimizer runs (controller x restart x scalar/front); the test-seed evaluations need all of a controller's
// runs, so an unsharded run or the merge does them.
#include "commands/tune.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "api/config.hpp"
#include "engine/controller_runs.hpp"
#include "outputs/output_folder.hpp"
#include "study/record.hpp"
#include "study/study.hpp"

namespace ipbench::commands {
namespace fs = std::filesystem;
using namespace ipbench::tune;  // this file is the tune command over that study
using nlohmann::json;

int command_tune(const TuneOptions& o, std::ostream& log) {
  const TuneStudy p = prepare_study(o);
  const sim::Scenario& s = p.ex.scenario();
  const TuningSpec& spec = p.spec;
  const study::Shard shard{o.shard_index, o.shard_count};
  // Outputs are checked, locked and staged before any optimizer runs.
  std::unique_ptr<outputs::OutputFile> shard_file;
  std::unique_ptr<outputs::OutputFolder> folder;
  study::RunOptions ro;
  ro.shard = shard;
  ro.resume = o.resume;
  if (shard.active()) {
    shard_file = std::make_unique<outputs::OutputFile>((fs::path(p.out_dir) / shard.file_name()).string());
    ro.journal = fs::path(p.out_dir) / fmt::format(".tune.resume-shard-{}-of-{}.jsonl", shard.index, shard.count);
  } else {
    folder = std::make_unique<outputs::OutputFolder>(p.out_dir, "tuning.json");
    const fs::path out = fs::absolute(p.out_dir).lexically_normal();
    ro.journal = out.parent_path() / ("." + out.filename().string() + ".resume.jsonl");
  }
  ro.work = {.jobs = o.jobs, .unit = "optimizer runs", .progress = o.progress};
  ro.isolation = engine::isolation_for(s, o.isolation);
  study::check_resume(p.key, ro);
  log << fmt::format("tuning {} controller(s) of {} ({}): {} episodes each ({} per candidate x {} candidates x {} restarts){}\n",
                     p.targets.size(), s.name, s.preset, spec.episodes_used(), spec.episodes_per_candidate(),
                     spec.candidates_per_restart(), spec.restarts,
                     spec.front.enabled ? fmt::format(", the front {} more in {} runs and the validation up to {} more",
                                                      spec.front_episodes_used(), spec.front_runs() * spec.restarts,
                                                      spec.front.finalists * spec.episodes_per_validation())
                                        : std::string());
  study::RunSummary summary;
  const study::Records runs = study::run_study(
      p.key, p.ids,
      [&](std::size_t i) { return run_optimizer_item(p, i); },
      ro, &summary);
  if (o.resume) log << fmt::format("tune: {} optimizer runs done before, resumed\n", summary.resumed);
  int rc = 0;
  if (shard_file) {
    shard_file->write(study::shard_document(p.key, shard, runs));
    shard_file->commit();
    log << "wrote " << shard_file->final_path() << " (`ipbench merge` runs the test seeds)\n";
    for (const auto& [id, r] : runs)
      if (study::is_worker_failure(r)) rc = 1;
  } else {
    rc = finish_study(o, p, runs, *folder, log);
  }
  study::finish_journal(ro.journal);
  return rc;
}

int merge_tune(const study::MergedShards& shards, const TuneOptions& given, std::ostream& log) {
  study::check_kind(shards, "tune");
  TuneOptions o = given;
  const json& r = shards.overrides;
  if (!given.plugins.empty() && json(given.plugins) != r.at("plugins"))
    throw ConfigError("merge: --plugin " + json(given.plugins).dump() + " differs from the shards' " + r.at("plugins").dump());
  o.scenario_path = shards.source.value("scenario_file", std::string());
  o.overrides = {};
  if (!r.at("preset").is_null()) o.overrides.preset = r.at("preset").get<std::string>();
  o.overrides.set = r.at("sets").get<std::vector<std::string>>();
  o.overrides.controllers = r.at("controllers").get<std::vector<std::string>>();
  o.plugins = r.at("plugins").get<std::vector<std::string>>();
  o.spec = {};
  if (!r.at("budget").is_null()) o.spec.budget_episodes = r.at("budget").get<int>();
  if (!r.at("seed").is_null()) o.spec.seed = r.at("seed").get<std::uint64_t>();
  o.spec.front = r.at("front").get<bool>();
  o.shard_index = o.shard_count = 0;
  const TuneStudy p = prepare_study(o);
  if (p.key.spec != shards.spec)
    throw ConfigError(o.scenario_path + ": not the scenario the shards tuned (its resolved scenario or tuning block differs)");
  study::check_plugins(shards, p.key.plugins);
  study::check_complete(p.ids, shards.records);
  outputs::OutputFolder folder(p.out_dir, "tuning.json");
  log << fmt::format("merge: {} optimizer runs from {} shard files\n", shards.records.size(), shards.files.size());
  return finish_study(o, p, shards.records, folder, log);
}

}  // namespace ipbench::commands
