#include "commands/tuned_inputs.hpp"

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

}  // namespace ipbench::commands
