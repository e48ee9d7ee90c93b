// ipbench command line: run, list, linearize, design. Exit codes: 0 ok, 1 a run failed, 2 bad input.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>

#include "control/riccati.hpp"
#include "plant/cartpole_plant.hpp"
#include "sim/app.hpp"

namespace {

void add_overrides(CLI::App* cmd, ipbench::sim::ScenarioOverrides& o, std::string& preset) {
  cmd->add_option("--preset", preset, "plant preset, overrides the scenario's")->check(CLI::IsMember({"paper", "ctms"}));
  cmd->add_option("--set", o.set, "override a scenario key, e.g. --set plant.pole_mass_kg=0.25 (repeatable)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ipbench: one MuJoCo cart-pole plant, many controllers, honest metrics"};
  app.require_subcommand(1);
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");

  ipbench::sim::RunOptions run;
  std::string preset;
  bool json = false;
  std::string model, design_controller;

  auto* run_cmd = app.add_subcommand("run", "run a scenario with its controllers");
  run_cmd->add_option("scenario", run.scenario_path, "scenario YAML file")->required();
  run_cmd->add_option("--controller", run.overrides.controllers, "run only this controller (repeatable)");
  run_cmd->add_option("--out", run.out_dir, "output folder (default results/<scenario name>)");
  run_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  add_overrides(run_cmd, run.overrides, preset);

  auto* list_cmd = app.add_subcommand("list", "print the registered controller names");
  list_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");

  auto* lin_cmd = app.add_subcommand("linearize", "analytic and MuJoCo linear models about upright");
  lin_cmd->add_option("--model", model, "MJCF file (default: the built-in cart-pole)");
  lin_cmd->add_flag("--json", json, "print JSON");
  ipbench::sim::ScenarioOverrides lin_overrides;
  add_overrides(lin_cmd, lin_overrides, preset);

  auto* design_cmd = app.add_subcommand("design", "design one controller of a scenario and report it");
  design_cmd->add_option("scenario", run.scenario_path, "scenario YAML file")->required();
  design_cmd->add_option("--controller", design_controller, "controller name")->required();
  design_cmd->add_flag("--json", json, "print JSON");
  design_cmd->add_option("--plugin", plugins, "load a controller plugin (shared library); repeatable");
  add_overrides(design_cmd, run.overrides, preset);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!preset.empty()) {
    run.overrides.preset = preset;
    lin_overrides.preset = preset;
  }
  run.plugins = plugins;
  try {
    if (*run_cmd) return ipbench::sim::command_run(run, std::cerr);
    if (*list_cmd) return ipbench::sim::command_list(plugins, std::cout);
    if (*lin_cmd) return ipbench::sim::command_linearize(model, lin_overrides, json, std::cout);
    if (*design_cmd) return ipbench::sim::command_design(run, design_controller, json, std::cout);
  } catch (const ipbench::ConfigError& e) {
    std::cerr << "ipbench: error: " << e.what() << "\n";
    return 2;
  } catch (const ipbench::plant::PlantError& e) {
    std::cerr << "ipbench: error: " << e.what() << "\n";
    return 2;
  } catch (const ipbench::control::DesignError& e) {
    std::cerr << "ipbench: error: design failed: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ipbench: error: " << e.what() << "\n";
    return 2;
  }
  return 2;
}
