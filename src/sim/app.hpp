#pragma once
// The commands of the ipbench program, callable from the CLI and from tests. Each returns the exit code:
// 0 success, 1 a run failed, 2 bad input (ConfigError and the like are caught by the CLI).
#include <nlohmann/json.hpp>

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace ipbench::sim {

/// A configured controller with the context and resolved YAML it was built from.
struct ConfiguredController {
  ControllerEntry entry;
  ControllerPtr controller;
  ControllerContext context;
  YAML::Node resolved_block;
};

/// The controllers a scenario can use: the built-ins, the command line's plugins, then the scenario's `plugins:`;
/// errors in the scenario's name the scenario file and key.
std::vector<ControllerFactory> scenario_catalog(const Scenario& scenario, const std::vector<std::string>& cli_plugins);

/// A controller's default YAML with its `by_preset: {PRESET: {...}}` section merged in for this preset.
YAML::Node controller_defaults(const ControllerFactory& factory, const std::string& preset);

/// The linear design model of a scenario's plant (analytic or MuJoCo, as the scenario says).
ControllerContext make_context(const Scenario& scenario, const plant::CartPoleModel& model);

/// Creates and configures one controller of the scenario; ConfigError on a bad block or failed design.
ConfiguredController configure_controller(const Scenario& scenario, const ControllerEntry& entry,
                                          const std::vector<ControllerFactory>& catalog,
                                          const ControllerContext& context);

struct RunOptions {
  std::string scenario_path;
  ScenarioOverrides overrides;
  std::vector<std::string> plugins;
  std::string out_dir;  ///< default results/<scenario name>
};

/// `ipbench run`: every controller of the scenario, metrics.json + <controller>/trace.csv + resolved scenario.
int command_run(const RunOptions& options, std::ostream& log);
/// `ipbench list`: one registered controller name per line.
int command_list(const std::vector<std::string>& plugins, std::ostream& out);
/// `ipbench linearize`: analytic and MuJoCo linear models as JSON (or a readable table).
int command_linearize(const std::string& model, const ScenarioOverrides& overrides, bool json, std::ostream& out);
/// `ipbench design`: gains, closed-loop poles, state space of one controller.
int command_design(const RunOptions& options, const std::string& controller, bool json, std::ostream& out);

/// The design model as the controller sees it: outputs are the measured ones, or the full state when the
/// controller reads the true state; D = 0. Pair it with the report's state_space for closed-loop analysis.
control::StateSpace plant_seen_by(const ControllerContext& context, const DesignReport& report);

/// The design report of a configured controller as JSON (gains, poles, state_space, warnings).
nlohmann::json design_json(const ConfiguredController& configured);

}  // namespace ipbench::sim
