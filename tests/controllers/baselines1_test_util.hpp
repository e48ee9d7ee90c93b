#pragma once
// Shared helpers of the pid, fuzzy and fsmc controller tests: configure from YAML, run scenarios, read results.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "experiment.hpp"

namespace ipbench::test {

/// Configures controller `type` (instance name = type) from a YAML block on a preset plant.
/// `scenario_extra` is YAML merged at the top of the scenario (e.g. "control: {u_max: 1}").
inline TestController configure(const std::string& type, const std::string& preset, const std::string& block_yaml = "{}",
                                std::vector<std::string> sets = {}, const std::string& scenario_extra = "") {
  sim::ScenarioOverrides o;
  o.preset = preset;
  o.set = std::move(sets);
  const std::string yaml = "name: t\nplant: {preset: paper}\n" + scenario_extra + "\ncontrollers:\n  " + type + ": " +
                           block_yaml + "\n";
  return first_controller(prepare_yaml(yaml, type + "_test.yaml", o));
}

/// Runs scenarios/<file> with one controller on a preset (plus --set style overrides).
inline sim::RunResult run_scenario(const std::string& file, const std::string& type, const std::string& preset,
                                   std::vector<std::string> sets = {}) {
  return run_shipped(file, type, preset, std::move(sets));
}

inline Eigen::MatrixXd gain(const TestController& cc, const std::string& name) {
  for (const auto& [n, m] : cc.controller->design_report().gains)
    if (n == name) return m;
  ADD_FAILURE() << "no gain " << name;
  return Eigen::MatrixXd();
}

inline double scalar(const TestController& cc, const std::string& name) {
  for (const auto& [n, v] : cc.controller->design_report().scalars)
    if (n == name) return v;
  ADD_FAILURE() << "no scalar " << name;
  return 0.0;
}

/// The acceptance check on scenarios/impulse_1N.yaml.
inline void expect_impulse_acceptance(const std::string& type, const std::string& preset) {
  const sim::RunResult r = run_scenario("impulse_1N.yaml", type, preset);
  EXPECT_EQ(r.failure, sim::FailureReason::none) << type << " " << preset << ": " << sim::failure_reason_name(r.failure);
  EXPECT_LE(r.metrics.max_abs_theta_rad, 0.05) << type << " " << preset;
  EXPECT_TRUE(r.metrics.settled) << type << " " << preset;
}

inline std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

}  // namespace ipbench::test
