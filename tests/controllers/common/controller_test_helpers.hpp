#pragma once
// Configuring a built-in controller from YAML and running it through a scenario, for the controller tests.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "experiment.hpp"

namespace ipbench::test {

/// A prepared experiment and its one configured controller (a copy shares the experiment).
struct Configured {
  std::shared_ptr<engine::Experiment> experiment;
  const sim::Scenario& scenario;
  const plant::CartPoleModel* model;
  TestController cc;
  DesignReport report() const { return cc.controller->design_report(); }
};

/// `name` configured from `block_yaml` (its block under controllers:) on the impulse_1N scenario of `preset`,
/// with extra --set assignments.
inline Configured configure(const std::string& name, const std::string& preset, const std::string& block_yaml = "{}",
                            std::vector<std::string> sets = {}) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  o.set = std::move(sets);
  const std::string yaml =
      "name: t\nduration_s: 6.0\nseed: 1\nplant: {preset: paper, timestep_s: 0.001, integrator: RK4}\n"
      "control: {period_s: 0.01}\n"
      "sensors: {outputs: [x, theta], noise_percent: 1, full_scale: {x: 0.1, theta: 0.05}}\n"
      "disturbances: [{type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}]\n"
      "controllers:\n  " + name + ": " + block_yaml + "\n";
  const auto ex = prepare_yaml(yaml, name + "_test.yaml", o);
  return Configured{ex, ex->scenario(), &ex->model(), first_controller(ex)};
}

/// The shipped scenarios/impulse_1N.yaml run with only `name`, on `preset`.
inline sim::RunResult run_impulse(const std::string& name, const std::string& preset,
                                  std::vector<std::string> sets = {}) {
  return run_shipped("impulse_1N.yaml", name, preset, std::move(sets));
}

inline Eigen::MatrixXd gain(const DesignReport& r, const std::string& name) {
  for (const auto& [n, m] : r.gains)
    if (n == name) return m;
  ADD_FAILURE() << "no gain " << name;
  return {};
}

inline double scalar(const DesignReport& r, const std::string& name) {
  for (const auto& [n, v] : r.scalars)
    if (n == name) return v;
  ADD_FAILURE() << "no scalar " << name;
  return 0.0;
}

inline Eigen::MatrixXd matrix_from_json(const nlohmann::json& j) {
  const Eigen::Index rows = static_cast<Eigen::Index>(j.size());
  const Eigen::Index cols = rows ? static_cast<Eigen::Index>(j[0].size()) : 0;
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c) M(r, c) = j[r][c].get<double>();
  return M;
}

/// `ipbench linearize --json --preset PRESET`, parsed.
inline nlohmann::json linearize_json(const std::string& preset) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  std::ostringstream out;
  EXPECT_EQ(commands::command_linearize("", o, true, out), 0);
  return nlohmann::json::parse(out.str());
}

/// The acceptance check of issue 4 on one run: no failure, |theta| <= 0.05 rad, settled.
inline void expect_impulse_ok(const sim::RunResult& r, const std::string& what) {
  EXPECT_EQ(r.failure, sim::FailureReason::none) << what;
  EXPECT_LE(r.metrics.max_abs_theta_rad, 0.05) << what;
  EXPECT_TRUE(r.metrics.settled) << what;
}

}  // namespace ipbench::test
