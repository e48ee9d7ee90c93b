#include "report/table4.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <optional>

#include "app/catalog.hpp"
#include "app/data_files.hpp"
#include "app/journal.hpp"
#include "app/output_folder.hpp"
#include "app/shards.hpp"
#include "app/writers.hpp"
#include "engine/controller_runs.hpp"
#include "report/table4_rows.hpp"
#include "engine/work_pool.hpp"
#include "report/table4_writers.hpp"

namespace ipbench::report {
namespace fs = std::filesystem;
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

engine::Codec<ItemResult> item_codec(const std::vector<const Item*>& todo) {
  return {[](const ItemResult& r) {
            const std::vector<std::uint8_t> b = json::to_cbor(item_record(r));
            return std::string(b.begin(), b.end());
          },
          [](const std::string& s) { return item_from_record(json::from_cbor(s)); },
          [&todo](std::size_t i, const engine::WorkerFailure& f) { return ItemResult{failed_item_json(*todo[i], f)}; }};
}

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

// Runs the selected items in the engine's workers; results by item id, recorded in the journals as they come.
void run_items(const Table4Runner& runner, const std::vector<const Item*>& todo, const Table4Options& o,
               std::map<std::string, app::Journal>& journals, Results& results, Timing& timing, std::ostream& log) {
  if (todo.empty()) return;
  engine::IsolationOptions iso = engine::isolation_for(runner.preset(todo.front()->preset).scenario(), o.isolation);
  iso.label = [&](std::size_t i) { return todo[i]->id(); };
  engine::map_contained<ItemResult>(
      todo.size(),
      [&](std::size_t i) {
        try {
          ItemResult r;
          r.value = runner.run(*todo[i], todo[i]->task == Task::nominal ? &r.step_cost_ns : nullptr);
          return r;
        } catch (const std::bad_alloc&) {
          throw;
        } catch (const std::exception& e) {
          throw ConfigError(todo[i]->id() + ": " + e.what());
        }
      },
      item_codec(todo), {.jobs = o.jobs, .unit = "items", .progress = &log}, iso,
      [&](std::size_t i, const ItemResult& r) {
        results[todo[i]->id()] = r.value;
        if (r.step_cost_ns >= 0) timing[todo[i]->id()] = r.step_cost_ns;
        journals.at(todo[i]->preset).append(todo[i]->id(), item_record(r));
      });
}

// What a command writes, opened (checked, locked, staged) before any computing: the shard file, or one folder
// per preset, each replaced as a unit.
struct Outputs {
  std::unique_ptr<app::OutputFile> shard;
  std::map<std::string, std::unique_ptr<app::OutputFolder>> presets;
};

Outputs open_outputs(const Table4Options& o, const std::vector<std::string>& presets) {
  Outputs out;
  if (o.shard_count > 0)
    out.shard = std::make_unique<app::OutputFile>(
        (fs::path(o.out_dir) / fmt::format("shard-{}-of-{}.json", o.shard_index, o.shard_count)).string());
  else
    for (const auto& p : presets)
      out.presets[p] = std::make_unique<app::OutputFolder>((fs::path(o.out_dir) / p).string(), "table4.json");
  return out;
}

void write_all(const Table4Plan& plan, const Table4Options& o, const Table4Runner& runner, const Results& results,
               const Timing& timing, const Blocks& blocks, Outputs& outputs, std::ostream& log) {
  const PaperValues paper = load_paper_values(app::data_file("data/table4_paper.csv"));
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
        if (!is_fault(r->second)) continue;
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

// What a journal must match to be resumed: everything that decides the items' results.
json run_key(const Table4Plan& plan, const Table4Options& o) {
  json provenance = app::provenance_json();
  return {{"spec", app::yaml_text(plan.spec.resolved)}, {"presets", plan.presets}, {"controllers", plan.controllers},
          {"sets", plan.sets}, {"plugins", o.plugins}, {"shard", {o.shard_index, o.shard_count}},
          {"ipbench", provenance.value("ipbench_version", json())}, {"revision", provenance.value("git_revision", json())},
          {"dirty", provenance.value("git_tree_dirty", json())}};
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
  if (!o.figures) words.emplace_back("--no-figures");
  return words;
}

}  // namespace

int command_table4(const Table4Options& o, std::ostream& log) {
  Table4Plan plan = make_plan(load_table4_spec(o.spec_path), app::controller_catalog(o.plugins), o.presets, o.sets,
                              o.controllers);
  plan.tuned_dir = o.tuned_dir;
  plan.tuning_tables_dir = o.tuning_tables_dir;
  plan.command_options = command_options(o);
  const Table4Runner runner(plan);
  std::vector<const Item*> todo;
  for (size_t i = 0; i < plan.items.size(); ++i)
    if (app::in_shard(i, o.shard_index, o.shard_count)) todo.push_back(&plan.items[i]);
  std::map<std::string, engine::WorkerFailure> configure_failures;
  const Blocks blocks = configure_all(plan, runner, o, configure_failures, log);
  // Every output is checked, locked and staged before any item runs (an unwritable --out fails now); the
  // journals beside the preset folders are written under the same locks.
  Outputs outputs = open_outputs(o, plan.presets);

  std::map<std::string, app::Journal> journals;
  const json key = run_key(plan, o);
  const std::string shard_suffix = o.shard_count > 0 ? fmt::format("-shard-{}-of-{}", o.shard_index, o.shard_count) : "";
  for (const auto& preset : plan.presets)
    journals.try_emplace(preset, fs::path(o.out_dir) / ("." + preset + ".resume" + shard_suffix + ".jsonl"), "table4", key,
                         o.resume);
  Results results;
  Timing timing;
  std::vector<const Item*> remaining;
  std::size_t resumed = 0;
  for (const Item* it : todo) {
    const app::Journal& j = journals.at(it->preset);
    const auto found = j.loaded().find(it->id());
    const std::optional<ItemResult> done_result =
        found == j.loaded().end() ? std::nullopt : std::optional<ItemResult>(item_from_record(found->second));
    const auto* done = done_result ? &*done_result : nullptr;
    const auto failed = configure_failures.find(it->preset + "/" + it->controller);
    if (done) {
      results[it->id()] = done->value;
      if (done->step_cost_ns >= 0) timing[it->id()] = done->step_cost_ns;
      ++resumed;
    } else if (failed != configure_failures.end()) {
      results[it->id()] = failed_item_json(*it, failed->second);
    } else {
      remaining.push_back(it);
    }
  }
  log << fmt::format("table4: {} controllers x {} presets, {} of {} items{}, {} workers ({} isolation)\n",
                     plan.controllers.size(), plan.presets.size(), todo.size(), plan.items.size(),
                     o.resume ? fmt::format(" ({} done before, resumed)", resumed) : "", engine::resolve_jobs(o.jobs),
                     engine::isolation_name(o.isolation));
  run_items(runner, remaining, o, journals, results, timing, log);
  const bool faults = report_faults(plan, results, log);
  if (o.shard_count > 0) {
    const json shard = {{"shard", o.shard_index}, {"of", o.shard_count}, {"presets", plan.presets},
                        {"controllers", plan.controllers}, {"items", results}, {"timing_ns", timing}};
    outputs.shard->write(shard.dump(1) + "\n");
    outputs.shard->commit();
    log << "wrote " << outputs.shard->final_path() << "\n";
  } else {
    write_all(plan, o, runner, results, timing, blocks, outputs, log);
  }
  for (auto& [preset, j] : journals) j.remove();
  return faults ? 1 : 0;
}

int command_merge(const std::vector<std::string>& dirs, const Table4Options& o, std::ostream& log) {
  Results results;
  Timing timing;
  std::vector<std::string> presets, controllers;
  for (const auto& [f, j] : app::read_shard_files(dirs)) {
    const auto p = j.at("presets").get<std::vector<std::string>>();
    const auto c = j.at("controllers").get<std::vector<std::string>>();
    if (presets.empty()) {
      presets = p;
      controllers = c;
    } else if (p != presets || c != controllers) {
      throw ConfigError(f.string() + ": shard of a different run (presets or controllers differ)");
    }
    for (const auto& [k, v] : j.at("items").items()) results[k] = v;
    for (const auto& [k, v] : j.at("timing_ns").items()) timing[k] = v.get<double>();
  }
  Table4Plan plan = make_plan(load_table4_spec(o.spec_path), app::controller_catalog(o.plugins), presets, o.sets);
  plan.tuned_dir = o.tuned_dir;
  plan.tuning_tables_dir = o.tuning_tables_dir;
  plan.command_options = command_options(o);
  if (plan.controllers != controllers)
    throw ConfigError("merge: the shards ran controllers " + json(controllers).dump() + " but this ipbench has " +
                      json(plan.controllers).dump() + " (pass the same --plugin options)");
  for (const auto& it : plan.items)
    if (!results.count(it.id())) throw ConfigError("merge: missing result for item " + it.id() + " (a shard is missing)");
  const Table4Runner runner(plan);
  log << fmt::format("merge: {} items from {} folders\n", results.size(), dirs.size());
  std::map<std::string, engine::WorkerFailure> configure_failures;
  const Blocks blocks = configure_all(plan, runner, o, configure_failures, log);
  Outputs outputs = open_outputs(o, plan.presets);
  write_all(plan, o, runner, results, timing, blocks, outputs, log);
  return report_faults(plan, results, log) ? 1 : 0;
}

}  // namespace ipbench::report
