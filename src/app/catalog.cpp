#include "app/catalog.hpp"

#include <algorithm>

#include "app/plugins.hpp"
#include "controllers/registry.hpp"

namespace ipbench::app {

engine::Catalog controller_catalog(const std::vector<std::string>& plugin_paths) {
  engine::Catalog all = builtin_controllers();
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

}  // namespace ipbench::app
