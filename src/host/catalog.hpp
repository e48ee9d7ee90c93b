#pragma once
// Which controllers a command can use: the built-ins (the only place outside controllers/ that knows them)
// and the plugins named on the command line or in the scenario. Also the one way a command prepares a
// scenario file: load, pick the catalog, hand both to the engine.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "engine/experiment.hpp"

namespace ipbench::host {

/// Built-in controllers, then those registered in this process (register_session_controller), then the plugins',
/// checking that names are unique.
engine::Catalog controller_catalog(const std::vector<std::string>& plugin_paths);

/// What identifies the plugin controllers of a catalog: {NAME: {"library": PATH, "sha256": HEX}} for each controller
/// a plugin library provides (built-ins and session registrations have none). Studies put it in their key, so a
/// plugin rebuilt between shards or before --resume is refused, and every output's provenance records it.
nlohmann::json plugin_fingerprints(const engine::Catalog& catalog);

/// Adds a controller type made by code in this process (the Python bindings register Python classes here) to
/// every catalog built from now on; it runs wherever built-ins run, forked workers included. Throws ConfigError
/// when a built-in or an earlier registration has the name. Not thread-safe: register before running.
void register_session_controller(ControllerFactory factory);
/// Removes a registration (no-op for an unknown name); returns whether there was one.
bool unregister_session_controller(const std::string& name);
/// The registrations of this process, in order.
const std::vector<ControllerFactory>& session_controllers();

/// The controllers a scenario can use: the built-ins, the command line's plugins, then the scenario's `plugins:`;
/// errors in the scenario's name the scenario file and key.
engine::Catalog scenario_catalog(const sim::Scenario& scenario, const std::vector<std::string>& cli_plugins);

/// Loads a scenario file with the overrides and prepares it (plant, context, every controller configured)
/// with the catalog of scenario_catalog(); with ConfigureWhen::later the controllers are left for the caller to
/// configure (in isolated workers). Throws ConfigError (or PlantError) on bad input.
engine::Experiment load_experiment(const std::string& path, const sim::ScenarioOverrides& overrides,
                                   const std::vector<std::string>& cli_plugins = {},
                                   engine::ConfigureWhen when = engine::ConfigureWhen::now);

/// The same for a scenario already parsed (tests, programmatic use).
engine::Experiment prepare_experiment(sim::Scenario scenario, const std::vector<std::string>& cli_plugins = {},
                                      engine::ConfigureWhen when = engine::ConfigureWhen::now);

}  // namespace ipbench::host
