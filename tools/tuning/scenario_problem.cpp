#include "engine/experiment.hpp"
#include "tools/tuning/sampled_lq.hpp"

namespace ipbench::tuning {

LqProblem problem_from_scenario(const std::string& scenario_path, const std::string& preset, double bias_N) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  o.require_controllers = false;
  const engine::Experiment ex = engine::Experiment::plant_only(sim::load_scenario(scenario_path, o));
  const sim::Scenario& s = ex.scenario();
  const ControllerContext& ctx = ex.context();
  if (ctx.output_names != std::vector<std::string>{"x", "theta"})
    throw ConfigError(scenario_path + ": the tuning cost expects sensors.outputs [x, theta]");
  LqProblem p;
  p.plant = control::measured_plant(ctx.plant, ctx.output_matrix);
  p.C = p.plant.C;
  p.noise_std = Eigen::Map<const Eigen::VectorXd>(ctx.noise_std.data(), static_cast<Eigen::Index>(ctx.noise_std.size()));
  p.period_s = ctx.control_period_s;
  p.duration_s = s.duration_s;
  p.bias_N = bias_N;
  bool have_pulse = false;
  for (const auto& d : s.disturbances.items())
    if (d.type == sim::DisturbanceType::pulse && !have_pulse) {
      p.pulse_start_s = d.start_s;
      p.pulse_duration_s = d.end_s - d.start_s;
      p.pulse_N = d.amplitude_N;
      have_pulse = true;
    }
  if (!have_pulse) throw ConfigError(scenario_path + ": the tuning cost needs a pulse disturbance");
  p.Q = Eigen::Vector4d(1000.0, 0.0, 1000.0, 0.0).asDiagonal();
  p.R = 1.0;
  return p;
}

}  // namespace ipbench::tuning
