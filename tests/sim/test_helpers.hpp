#pragma once
// Builds scenarios from YAML text for tests.
#include <string>

#include "sim/scenario.hpp"

namespace ipbench::test {

inline sim::Scenario scenario_from(const std::string& yaml, sim::ScenarioOverrides overrides = {},
                                   const std::string& file = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/test.yaml") {
  auto src = std::make_shared<ConfigSource>();
  src->file = file;
  return sim::parse_scenario(load_yaml_string(yaml, file), src, overrides);
}

inline const char* kImpulseYaml = R"(
name: t
duration_s: 6
plant: {preset: paper}
sensors: {outputs: [x, theta], noise_percent: 1}
disturbances: [{type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}]
controllers: {lqr: {}}
)";

}  // namespace ipbench::test
