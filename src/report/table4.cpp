#include "report/table4.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "app/catalog.hpp"
#include "app/data_files.hpp"
#include "app/output_folder.hpp"
#include "app/writers.hpp"
#include "engine/work_pool.hpp"
#include "report/table4_writers.hpp"

namespace ipbench::report {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Results = std::map<std::string, json>;
using Timing = std::map<std::string, double>;

// Runs the selected items on the engine's worker pool; results by item id. An item's error names the item.
void run_items(const Table4Runner& runner, const std::vector<const Item*>& todo, int jobs, Results& results,
               Timing& timing, std::ostream& log) {
  std::vector<double> cost(todo.size(), -1.0);
  const std::vector<json> out = engine::map_work<json>(
      todo.size(),
      [&](std::size_t i) {
        try {
          return runner.run(*todo[i], todo[i]->task == Task::nominal ? &cost[i] : nullptr);
        } catch (const std::exception& e) {
          throw ConfigError(todo[i]->id() + ": " + e.what());
        }
      },
      {.jobs = jobs, .unit = "items", .progress = &log});
  for (size_t i = 0; i < todo.size(); ++i) {
    results[todo[i]->id()] = out[i];
    if (cost[i] >= 0) timing[todo[i]->id()] = cost[i];
  }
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
               const Timing& timing, Outputs& outputs, std::ostream& log) {
  const PaperValues paper = load_paper_values(app::data_file("data/table4_paper.csv"));
  for (const auto& preset : plan.presets)
    write_preset({plan, runner, preset, results, timing, paper, *outputs.presets.at(preset), o.figures}, log);
}

}  // namespace

int command_table4(const Table4Options& o, std::ostream& log) {
  const Table4Plan plan = make_plan(load_table4_spec(o.spec_path), app::controller_catalog(o.plugins), o.presets);
  const Table4Runner runner(plan);
  Outputs outputs = open_outputs(o, plan.presets);
  std::vector<const Item*> todo;
  for (size_t i = 0; i < plan.items.size(); ++i)
    if (o.shard_count == 0 || static_cast<int>(i % static_cast<size_t>(o.shard_count)) == o.shard_index - 1)
      todo.push_back(&plan.items[i]);
  log << fmt::format("table4: {} controllers x {} presets, {} of {} items, {} workers\n", plan.controllers.size(),
                     plan.presets.size(), todo.size(), plan.items.size(), engine::resolve_jobs(o.jobs));
  Results results;
  Timing timing;
  run_items(runner, todo, o.jobs, results, timing, log);
  if (o.shard_count > 0) {
    const json shard = {{"shard", o.shard_index}, {"of", o.shard_count}, {"presets", plan.presets},
                        {"controllers", plan.controllers}, {"items", results}, {"timing_ns", timing}};
    outputs.shard->write(shard.dump(1) + "\n");
    outputs.shard->commit();
    log << "wrote " << outputs.shard->final_path() << "\n";
    return 0;
  }
  write_all(plan, o, runner, results, timing, outputs, log);
  return 0;
}

int command_merge(const std::vector<std::string>& dirs, const Table4Options& o, std::ostream& log) {
  Results results;
  Timing timing;
  std::vector<std::string> presets, controllers;
  for (const auto& d : dirs) {
    if (!fs::is_directory(d)) throw ConfigError(d + ": not a folder with shard-K-of-N.json files");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename().string().rfind("shard-", 0) == 0 && e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw ConfigError(d + ": no shard-K-of-N.json files in this folder");
    for (const auto& f : files) {
      std::ifstream in(f);
      json j;
      try {
        j = json::parse(in);
      } catch (const std::exception& e) {
        throw ConfigError(f.string() + ": not a shard file: " + e.what());
      }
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
  }
  const Table4Plan plan = make_plan(load_table4_spec(o.spec_path), app::controller_catalog(o.plugins), presets);
  if (plan.controllers != controllers)
    throw ConfigError("merge: the shards ran controllers " + json(controllers).dump() + " but this ipbench has " +
                      json(plan.controllers).dump() + " (pass the same --plugin options)");
  for (const auto& it : plan.items)
    if (!results.count(it.id())) throw ConfigError("merge: missing result for item " + it.id() + " (a shard is missing)");
  const Table4Runner runner(plan);
  Outputs outputs = open_outputs(o, plan.presets);
  log << fmt::format("merge: {} items from {} folders\n", results.size(), dirs.size());
  write_all(plan, o, runner, results, timing, outputs, log);
  return 0;
}

}  // namespace ipbench::report
