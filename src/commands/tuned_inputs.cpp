#include "commands/tuned_inputs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "api/config.hpp"

namespace ipbench::commands {
namespace fs = std::filesystem;

namespace {

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string tuned_dir_for(const std::string& dir, const std::string& preset) {
  const fs::path sub = fs::path(dir) / preset;
  return fs::exists(sub / "tuning.json") ? sub.string() : dir;
}

sim::TunedBlocks load_tuned_blocks(const std::string& dir) {
  sim::TunedBlocks t;
  t.dir = dir;
  const fs::path resolved = fs::path(dir) / "resolved_scenario.yaml";
  if (!fs::is_directory(dir) || !fs::exists(fs::path(dir) / "tuning.json") || !fs::exists(resolved))
    throw ConfigError("--tuned " + dir + ": expected a folder written by `ipbench tune` (tuning.json, "
                      "resolved_scenario.yaml and one <controller>.yaml per tuned controller)");
  const YAML::Node r = load_yaml_file(resolved.string());
  t.preset = r["plant"] && r["plant"]["preset"] ? r["plant"]["preset"].as<std::string>() : "none";
  t.scenario = r["name"] ? r["name"].as<std::string>() : "";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".yaml" && e.path().filename() != "resolved_scenario.yaml")
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const YAML::Node block = load_yaml_file(f.string());
    if (!block.IsMap()) throw ConfigError(f.string() + ":1: expected a controller block (a mapping) written by ipbench tune");
    t.blocks.emplace_back(f.stem().string(), block);
  }
  return t;
}

std::optional<table4::TuningTables> load_tuning_tables(const std::string& dir, const std::string& preset) {
  const fs::path d = tuned_dir_for(dir, preset);
  if (!fs::exists(d / "tuned.md")) return std::nullopt;
  const YAML::Node r = load_yaml_file((d / "resolved_scenario.yaml").string());
  if (!r["plant"] || r["plant"]["preset"].as<std::string>("") != preset) return std::nullopt;
  table4::TuningTables t;
  t.dir = dir;
  t.preset_dir = d.string();
  t.tuned_md = read_bytes(d / "tuned.md");
  if (fs::exists(d / "front.md")) t.front_md = read_bytes(d / "front.md");
  for (const char* f : {"convergence.png", "front.png"})
    if (fs::exists(d / f)) t.figures.emplace_back(f, read_bytes(d / f));
  return t;
}

void load_tuned_inputs(table4::Table4Plan& plan, const std::string& tuned_dir, const std::string& tuning_tables_dir) {
  plan.columns_tuned = !tuned_dir.empty();
  for (const auto& preset : plan.presets) {
    if (!tuned_dir.empty()) {
      plan.tuned_from[preset] = tuned_dir_for(tuned_dir, preset);
      plan.tuned[preset] = std::make_shared<const sim::TunedBlocks>(load_tuned_blocks(plan.tuned_from[preset]));
    }
    const std::string tables = !tuned_dir.empty() ? tuned_dir : tuning_tables_dir;
    if (tables.empty()) continue;
    if (auto t = load_tuning_tables(tables, preset)) plan.tuning_tables[preset] = std::move(*t);
  }
}

void load_stress_inputs(table4::Table4Plan& plan, const std::string& stress_dir) {
  if (stress_dir.empty()) return;
  if (!fs::is_directory(stress_dir))
    throw ConfigError("--stress " + stress_dir + ": expected a folder of `ipbench stress` outputs, DIR/<preset>/stress.json");
  for (const auto& preset : plan.presets) {
    const fs::path f = fs::path(stress_dir) / preset / "stress.json";
    if (!fs::exists(f)) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(read_bytes(f));
    } catch (const std::exception& e) {
      throw ConfigError(f.string() + ": not JSON (" + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("breaking_points") || !j.contains("scores") || !j.contains("effects"))
      throw ConfigError(f.string() + ": not a stress.json written by `ipbench stress` (no breaking_points, scores, effects)");
    if (j.value("preset", std::string()) != preset)
      throw ConfigError(f.string() + ": a stress of preset " + j.value("preset", std::string("?")) + ", not " + preset);
    if (j.value("tuned", false) != plan.columns_tuned)
      throw ConfigError(f.string() + (plan.columns_tuned ? ": a stress of the default blocks, where this table has the tuned ones (--tuned)"
                                                          : ": a stress of tuned blocks, where this table has the defaults"));
    j.erase("runs");
    j.erase("levels");
    plan.stress[preset] = std::move(j);
    plan.stress_from[preset] = f.parent_path().string();
  }
  if (plan.stress.empty())
    throw ConfigError("--stress " + stress_dir + ": no <preset>/stress.json for any preset of the table (" +
                      fmt::format("{}", fmt::join(plan.presets, ", ")) + "); expected the folder `ipbench stress` wrote "
                      "them under, e.g. results/stress/impulse_1N");
}

}  // namespace ipbench::commands
