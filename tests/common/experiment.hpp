#pragma once
// Preparing experiments in tests through the one engine path (host::prepare_experiment): a scenario from YAML
// text or a file, its plant and its controllers configured, kept alive by shared ownership.
#include <memory>
#include <string>
#include <vector>

#include "api/config.hpp"
#include "host/catalog.hpp"
#include "outputs/writers.hpp"
#include "engine/experiment.hpp"

namespace ipbench::test {

/// A prepared experiment and references to its first controller (valid while `experiment` lives; copies share it).
struct TestController {
  std::shared_ptr<engine::Experiment> experiment;
  ControllerPtr& controller;
  const ControllerContext& context;
  YAML::Node& resolved_block;
  const sim::Scenario& scenario;
  const plant::CartPoleModel& model;
};

/// The scenario in `yaml` (its messages name `file`) with the overrides, prepared.
inline std::shared_ptr<engine::Experiment> prepare_yaml(const std::string& yaml, const std::string& file,
                                                        const sim::ScenarioOverrides& overrides = {}) {
  auto src = std::make_shared<ConfigSource>();
  src->file = file;
  return std::make_shared<engine::Experiment>(
      host::prepare_experiment(sim::parse_scenario(load_yaml_string(yaml, file), src, overrides)));
}

/// The scenario file `path` with the overrides, prepared.
inline std::shared_ptr<engine::Experiment> prepare_file(const std::string& path, const sim::ScenarioOverrides& overrides = {}) {
  return std::make_shared<engine::Experiment>(host::load_experiment(path, overrides));
}

/// The experiment's first controller with everything a test reads about it.
inline TestController first_controller(std::shared_ptr<engine::Experiment> ex) {
  engine::ConfiguredController& cc = ex->controller(0);
  return TestController{ex, cc.controller, ex->context(), cc.resolved_block, ex->scenario(), ex->model()};
}

/// `ipbench design --json` of the controller, as a JSON object.
inline nlohmann::json design_json(const TestController& c) {
  return outputs::design_json(*c.experiment, c.experiment->controller(0));
}

/// A shipped scenario (scenarios/<file>) run once with only `controller` on `preset` (plus --set overrides).
inline sim::RunResult run_shipped(const std::string& file, const std::string& controller, const std::string& preset,
                                  std::vector<std::string> sets = {}) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  o.controllers = {controller};
  o.set = std::move(sets);
  return prepare_file(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/" + file, o)->run(0);
}

}  // namespace ipbench::test
