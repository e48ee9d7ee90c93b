#include "commands/table4.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <optional>

#include "host/catalog.hpp"
#include "host/data_files.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"
#include "engine/controller_runs.hpp"
#include "table4/rows.hpp"
#include "engine/work_pool.hpp"
#include "table4/writers.hpp"
#include "study/record.hpp"
#include "study/study.hpp"
#include "commands/tuned_inputs.hpp"

namespace ipbench::commands {
namespace fs = std::filesystem;
using namespace ipbench::table4;  // this file is the table4 command over that study
using nlohmann::json;

namespace {

using Results = std::map<std::string, json>;
using Timing = std::map<std::string, double>;
using Blocks = std::map<std::string, std::map<std::string, YAML::Node>>;  // preset -> controller -> resolved block

// What one item sends back: its result and, for the nominal run, the median step cost (wall time, kept apart
// from the results so that they stay deterministic).
struct ItemResult {
  json value;
  double step_cost_ns = -1.0;
};

json item_record(const ItemResult& r) { return {{"v", r.value}, {"c", r.step_cost_ns}}; }
ItemResult item_from_record(const json& j) { return {j.at("v"), j.at("c").get<double>()}; }

// Configures every controller of every preset once, in workers, before any item: a bad --set or block is bad
// input (exit 2) before anything is computed; a controller whose configure() crashes or hangs loses its items.
Blocks configure_all(const Table4Plan& plan, const Table4Runner& runner, const Table4Options& o,
                     std::map<std::string, engine::WorkerFailure>& failures, std::ostream& log) {
  Blocks blocks;
  for (const auto& preset : plan.presets) {
    const engine::Experiment& ex = runner.preset(preset);
    std::vector<sim::ControllerEntry> entries;
    for (const auto& c : plan.controllers) entries.push_back(runner.entry(preset, c));
    const std::vector<engine::ConfigureOutcome> out =
        engine::configure_contained(ex, entries, {.jobs = o.jobs}, engine::isolation_for(ex.scenario(), o.isolation));
    for (size_t i = 0; i < entries.size(); ++i) {
      blocks[preset][entries[i].name] = out[i].resolved_block;
      if (!out[i].failure) continue;
      failures[preset + "/" + entries[i].name] = *out[i].failure;
      log << fmt::format("table4: {}/{}: configure() failed in its worker: {}: {}; its items are marked failed\n", preset,
                         entries[i].name, sim::failure_reason_name(out[i].failure->reason), out[i].failure->detail);
    }
  }
  return blocks;
}

// What a command writes, opened (checked, locked, staged) before any computing: the shard file, or one folder
// per preset, each replaced as a unit.
struct Outputs {
  std::unique_ptr<outputs::OutputFile> shard;
  std::map<std::string, std::unique_ptr<outputs::OutputFolder>> presets;
};

Outputs open_outputs(const Table4Options& o, const std::vector<std::string>& presets) {
  Outputs out;
  if (o.shard_count > 0)
    out.shard = std::make_unique<outputs::OutputFile>(
        (fs::path(o.out_dir) / fmt::format("shard-{}-of-{}.json", o.shard_index, o.shard_count)).string());
  else
    for (const auto& p : presets)
      out.presets[p] = std::make_unique<outputs::OutputFolder>((fs::path(o.out_dir) / p).string(), "table4.json");
  return out;
}

void write_all(const Table4Plan& plan, const Table4Options& o, const Table4Runner& runner, const Results& results,
               const Timing& timing, const Blocks& blocks, Outputs& outputs, std::ostream& log) {
  const PaperValues paper = load_paper_values(host::data_file("data/table4_paper.csv"));
  for (const auto& preset : plan.presets)
    write_preset({plan, runner, preset, results, timing, paper, *outputs.presets.at(preset), o.figures,
                  blocks.at(preset), o.isolation, o.jobs},
                 log);
}

// One line per controller that failed its own items, naming it and why (the tables say it too).
bool report_faults(const Table4Plan& plan, const Results& results, std::ostream& log) {
  bool any = false;
  for (const auto& preset : plan.presets)
    for (const auto& c : plan.controllers) {
      int n = 0, of = 0;
      std::string first;
      for (const auto& it : plan.items) {
        if (it.preset != preset || it.controller != c) continue;
        const auto r = results.find(it.id());
        if (r == results.end()) continue;
        ++of;
        if (!study::is_fault(r->second)) continue;
        if (n++ == 0)
          first = fmt::format("{}: {}", r->second["failure_reason"].get<std::string>(),
                              r->second.value("failure_detail", std::string()));
      }
      if (n == 0) continue;
      any = true;
      log << fmt::format("table4: {}/{} FAILED {} of {} items, first: {}\n", preset, c, n, of, first);
    }
  return any;
}

// What decides the tables: the resolved spec and every option that changes a result. The spec file's path is
// only where the merge finds it again.
study::StudyKey study_key(const Table4Plan& plan, const Table4Options& o) {
  study::StudyKey key;
  key.kind = "table4";
  key.spec = outputs::yaml_text(plan.spec.resolved);
  key.overrides = {{"presets", plan.presets},   {"controllers", o.controllers},         {"sets", o.sets},
                   {"plugins", o.plugins},       {"tuned", o.tuned_dir},                 {"tuning_tables", o.tuning_tables_dir}, {"stress", o.stress_dir},
                   {"figures", o.figures}};
  key.plugins = host::plugin_fingerprints(plan.catalog);
  key.source = {{"spec_file", o.spec_path.empty() ? std::string() : fs::absolute(o.spec_path).lexically_normal().string()}};
  return key;
}

// See Table4Plan::command_options.
std::vector<std::string> command_options(const Table4Options& o) {
  std::vector<std::string> words;
  for (const auto& p : o.plugins) words.insert(words.end(), {"--plugin", p});
  if (!o.spec_path.empty()) words.insert(words.end(), {"--spec", o.spec_path});
  for (const auto& c : o.controllers) words.insert(words.end(), {"--controller", c});
  for (const auto& s : o.sets) words.insert(words.end(), {"--set", s});
  if (!o.tuned_dir.empty()) words.insert(words.end(), {"--tuned", o.tuned_dir});
  if (!o.tuning_tables_dir.empty()) words.insert(words.end(), {"--tuning-tables", o.tuning_tables_dir});
  if (!o.stress_dir.empty()) words.insert(words.end(), {"--stress", o.stress_dir});
  if (!o.figures) words.emplace_back("--no-figures");
  return words;
}

}  // namespace

namespace {

Table4Plan plan_for(const Table4Options& o) {
  Table4Plan plan = make_plan(load_table4_spec(o.spec_path), host::controller_catalog(o.plugins), o.presets, o.sets,
                              o.controllers);
  load_tuned_inputs(plan, o.tuned_dir, o.tuning_tables_dir);
  load_stress_inputs(plan, o.stress_dir);
  plan.command_options = command_options(o);
  return plan;
}

std::vector<std::string> item_ids(const Table4Plan& plan) {
  std::vector<std::string> ids;
  for (const auto& it : plan.items) ids.push_back(it.id());
  return ids;
}

// A record is {"v": the item's result, "c": the nominal run's median step cost [ns] or -1}: the cost is wall time,
// kept apart so the tables stay deterministic.
void split_records(const study::Records& records, Results& results, Timing& timing) {
  for (const auto& [id, r] : records) {
    results[id] = r.at("v");
    if (r.at("c").get<double>() >= 0) timing[id] = r.at("c").get<double>();
  }
}

}  // namespace

int command_table4(const Table4Options& o, std::ostream& log) {
  const Table4Plan plan = plan_for(o);
  const Table4Runner runner(plan);
  const study::Shard shard{o.shard_index, o.shard_count};
  std::map<std::string, engine::WorkerFailure> configure_failures;
  const Blocks blocks = configure_all(plan, runner, o, configure_failures, log);
  // Every output is checked, locked and staged before any item runs (an unwritable --out fails now); the
  // journal beside the preset folders is written under the same locks.
  Outputs outputs = open_outputs(o, plan.presets);

  const study::StudyKey key = study_key(plan, o);
  const std::vector<std::string> ids = item_ids(plan);
  study::RunOptions ro;
  ro.shard = shard;
  ro.resume = o.resume;
  ro.journal = fs::path(o.out_dir) /
               (shard.active() ? fmt::format(".table4.resume-shard-{}-of-{}.jsonl", shard.index, shard.count)
                               : std::string(".table4.resume.jsonl"));
  ro.work = {.jobs = o.jobs, .unit = "items", .progress = &log};
  ro.isolation = engine::isolation_for(runner.preset(plan.presets.front()).scenario(), o.isolation);
  study::check_resume(key, ro);
  const auto configure_failed = [&](std::size_t i) {
    const auto f = configure_failures.find(plan.items[i].preset + "/" + plan.items[i].controller);
    return f == configure_failures.end() ? nullptr : &f->second;
  };
  std::size_t in_shard = 0;
  for (std::size_t i = 0; i < ids.size(); ++i) in_shard += shard.holds(i);
  log << fmt::format("table4: {} controllers x {} presets, {} of {} items, {} workers ({} isolation)\n",
                     plan.controllers.size(), plan.presets.size(), in_shard, plan.items.size(),
                     engine::resolve_jobs(o.jobs), engine::isolation_name(o.isolation));
  study::RunSummary summary;
  study::Records records = study::run_study(
      key, ids,
      [&](std::size_t i) {
        const Item& it = plan.items[i];
        try {
          double cost_ns = -1.0;
          json v = runner.run(it, it.task == Task::nominal ? &cost_ns : nullptr);
          return json{{"v", std::move(v)}, {"c", cost_ns}};
        } catch (const std::bad_alloc&) {
          throw;
        } catch (const std::exception& e) {
          throw ConfigError(it.id() + ": " + e.what());
        }
      },
      ro, &summary,
      [&](std::size_t i, const engine::WorkerFailure& f) { return json{{"v", failed_item_json(plan.items[i], f)}, {"c", -1.0}}; },
      [&](std::size_t i) { return configure_failed(i) != nullptr; });
  // A controller whose configure() failed in its worker loses its items, recorded as that failure (not journaled:
  // a resume configures it again).
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (shard.holds(i))
      if (const auto* f = configure_failed(i)) records[ids[i]] = json{{"v", failed_item_json(plan.items[i], *f)}, {"c", -1.0}};
  if (o.resume) log << fmt::format("table4: {} items done before, resumed\n", summary.resumed);
  Results results;
  Timing timing;
  split_records(records, results, timing);
  const bool faults = report_faults(plan, results, log);
  if (shard.active()) {
    outputs.shard->write(study::shard_document(key, shard, records));
    outputs.shard->commit();
    log << "wrote " << outputs.shard->final_path() << "\n";
  } else {
    write_all(plan, o, runner, results, timing, blocks, outputs, log);
  }
  study::finish_journal(ro.journal);
  return faults ? 1 : 0;
}

int merge_table4(const study::MergedShards& shards, const Table4Options& given, std::ostream& log) {
  study::check_kind(shards, "table4");
  // The command line the shards ran, from what they recorded; merge's own options may only repeat it.
  Table4Options o = given;
  const json& r = shards.overrides;
  const auto check = [&](const char* what, const json& mine, const json& theirs) {
    if (mine != theirs)
      throw ConfigError(fmt::format("merge: {} {} differs from the shards' {} (leave it out: the shards recorded it)", what,
                                    mine.dump(), theirs.dump()));
  };
  if (!given.sets.empty()) check("--set", given.sets, r.at("sets"));
  if (!given.plugins.empty()) check("--plugin", given.plugins, r.at("plugins"));
  o.presets = r.at("presets").get<std::vector<std::string>>();
  o.controllers = r.at("controllers").get<std::vector<std::string>>();
  o.sets = r.at("sets").get<std::vector<std::string>>();
  o.plugins = r.at("plugins").get<std::vector<std::string>>();
  o.tuned_dir = r.at("tuned").get<std::string>();
  o.tuning_tables_dir = r.at("tuning_tables").get<std::string>();
  o.stress_dir = r.value("stress", std::string());
  o.figures = r.at("figures").get<bool>();
  if (given.spec_path.empty()) o.spec_path = shards.source.value("spec_file", std::string());
  o.shard_index = o.shard_count = 0;
  const Table4Plan plan = plan_for(o);
  if (outputs::yaml_text(plan.spec.resolved) != shards.spec.get<std::string>())
    throw ConfigError((o.spec_path.empty() ? std::string("the default spec") : o.spec_path) +
                      ": not the spec the shards ran (its resolved spec differs)");
  study::check_plugins(shards, host::plugin_fingerprints(plan.catalog));
  study::check_complete(item_ids(plan), shards.records);
  Results results;
  Timing timing;
  split_records(shards.records, results, timing);
  const Table4Runner runner(plan);
  log << fmt::format("merge: {} items from {} shard files\n", results.size(), shards.files.size());
  std::map<std::string, engine::WorkerFailure> configure_failures;
  const Blocks blocks = configure_all(plan, runner, o, configure_failures, log);
  Outputs outputs = open_outputs(o, plan.presets);
  write_all(plan, o, runner, results, timing, blocks, outputs, log);
  return report_faults(plan, results, log) ? 1 : 0;
}

}  // namespace ipbench::commands
