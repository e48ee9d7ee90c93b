#include "host/catalog.hpp"

#include <algorithm>
#include <filesystem>

#include "host/plugins.hpp"
#include "controllers/registry.hpp"

namespace ipbench::host {

namespace {
std::vector<ControllerFactory>& session_registry() {
  static std::vector<ControllerFactory> registry;
  return registry;
}
}  // namespace

void register_session_controller(ControllerFactory factory) {
  if (factory.name.empty() || !factory.create) throw ConfigError("register: a controller needs a name and a factory");
  for (const auto& b : builtin_controllers())
    if (b.name == factory.name)
      throw ConfigError("register: controller name '" + factory.name + "' is a built-in controller's");
  for (const auto& s : session_registry())
    if (s.name == factory.name)
      throw ConfigError("register: controller name '" + factory.name + "' is already registered (by " +
                        s.default_source + ")");
  session_registry().push_back(std::move(factory));
}

bool unregister_session_controller(const std::string& name) {
  auto& r = session_registry();
  const auto it = std::find_if(r.begin(), r.end(), [&](const ControllerFactory& f) { return f.name == name; });
  if (it == r.end()) return false;
  r.erase(it);
  return true;
}

const std::vector<ControllerFactory>& session_controllers() { return session_registry(); }

nlohmann::json plugin_fingerprints(const engine::Catalog& catalog) {
  nlohmann::json out = nlohmann::json::object();
  for (const ControllerFactory& f : catalog) {
    const std::string sha256 = loaded_plugin_sha256(f.default_source);
    if (!sha256.empty())
      out[f.name] = {{"library", std::filesystem::absolute(f.default_source).lexically_normal().string()},
                     {"sha256", sha256}};
  }
  return out;
}

engine::Catalog controller_catalog(const std::vector<std::string>& plugin_paths) {
  engine::Catalog all = builtin_controllers();
  all.insert(all.end(), session_registry().begin(), session_registry().end());
  for (const auto& p : plugin_paths) {
    ControllerFactory f = load_plugin(p);
    for (const auto& existing : all)
      if (existing.name == f.name)
        throw ConfigError(p + ": plugin controller name '" + f.name + "' is already registered (by " +
                          existing.default_source + ")");
    all.push_back(std::move(f));
  }
  return all;
}

engine::Catalog scenario_catalog(const sim::Scenario& s, const std::vector<std::string>& cli) {
  engine::Catalog catalog = controller_catalog(cli);
  for (const auto& p : s.plugins) {
    if (std::find(cli.begin(), cli.end(), p) != cli.end()) continue;
    try {
      ControllerFactory f = load_plugin(p);
      for (const auto& existing : catalog)
        if (existing.name == f.name)
          throw ConfigError(p + ": plugin controller name '" + f.name + "' is already registered");
      catalog.push_back(std::move(f));
    } catch (const ConfigError& e) {
      throw ConfigError(s.file + ": plugins: " + e.what());
    }
  }
  return catalog;
}

engine::Experiment prepare_experiment(sim::Scenario scenario, const std::vector<std::string>& cli_plugins,
                                      engine::ConfigureWhen when) {
  engine::Catalog catalog = scenario_catalog(scenario, cli_plugins);
  return engine::Experiment(std::move(scenario), std::move(catalog), when);
}

engine::Experiment load_experiment(const std::string& path, const sim::ScenarioOverrides& overrides,
                                   const std::vector<std::string>& cli_plugins, engine::ConfigureWhen when) {
  return prepare_experiment(sim::load_scenario(path, overrides), cli_plugins, when);
}

}  // namespace ipbench::host
