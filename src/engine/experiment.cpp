#include "engine/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <fmt/format.h>

#include "control/lti.hpp"

#include "sim/run_watch.hpp"

namespace ipbench::engine {

namespace {

std::string controller_names(const Catalog& catalog) {
  std::string s;
  for (const auto& f : catalog) s += (s.empty() ? "" : ", ") + f.name;
  return s;
}

}  // namespace

YAML::Node merged_block(const YAML::Node& defaults, const YAML::Node& user) {
  YAML::Node out = YAML::Clone(defaults);
  if (!out.IsMap()) out = YAML::Node(YAML::NodeType::Map);
  if (user.IsDefined() && user.IsMap()) deep_merge_yaml(out, user);
  return out;
}

YAML::Node controller_defaults(const ControllerFactory& factory, const std::string& preset) {
  YAML::Node defaults = YAML::Clone(load_yaml_string(factory.default_yaml, factory.default_source));
  if (!defaults.IsDefined() || defaults.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!defaults.IsMap()) throw ConfigError(factory.default_source + ":1: expected a mapping of default keys");
  const YAML::Node& cdef = defaults;
  // What `ipbench tune` may change (src/tune/tunables.hpp): not a key of the block itself.
  if (cdef["tunables"]) defaults.remove("tunables");
  if (cdef["by_preset"]) {
    const YAML::Node by_preset = YAML::Clone(cdef["by_preset"]);
    defaults.remove("by_preset");
    if (!by_preset.IsMap())
      throw ConfigError(factory.default_source + ":" + std::to_string(by_preset.Mark().line + 1) +
                        ": by_preset: expected a mapping of preset names to default overrides");
    const YAML::Node& cbp = by_preset;
    if (!preset.empty() && cbp[preset]) deep_merge_yaml(defaults, cbp[preset]);
  }
  return defaults;
}

namespace {

// The linear design model of a scenario's plant (analytic or MuJoCo, as the scenario says) and what the
// controllers are told about sensors, period, saturation and preview.
ControllerContext make_context(const sim::Scenario& s, const plant::CartPoleModel& model) {
  ControllerContext c;
  c.design_model = s.design_model;
  try {
    c.plant = s.design_model == "analytic" ? control::analytic_cartpole(model.parameters()) : model.linearize();
  } catch (const std::exception& e) {
    throw ConfigError(s.file + ": plant.design_model: cannot build the " + s.design_model + " model: " + e.what());
  }
  for (const auto& name : control::kStateNames) c.state_names.emplace_back(name);
  c.output_names = s.sensors.outputs;
  c.output_matrix = control::output_matrix(s.sensors.outputs);
  c.noise_std = s.sensors.noise_std;
  c.control_period_s = s.control_period_s;
  c.u_max_N = sim::effective_u_max_N(s, model);
  c.input_unit = s.input_unit;  // the actuator's bound too: designs see the loop's saturation
  c.reference_preview_s = s.reference_preview_s;
  c.x_ref_preview_samples = sim::preview_samples(s);
  c.preset = s.preset == "none" ? "" : s.preset;
  c.input_delay_s = s.input_chain.input_delay_s;
  c.input_delay_max_s = s.input_chain.input_delay_max_s;
  c.computation_delay = s.input_chain.computation_delay;
  c.measurement_delay_s = s.sensors.delay_s;
  c.resolution = s.sensors.resolution;
  return c;
}

// Creates and configures one controller; ConfigError naming the scenario file and key on a bad block, an
// unknown type or a failed design.
ConfiguredController configure_controller(const sim::Scenario& s, const sim::ControllerEntry& entry,
                                          const Catalog& catalog, const ControllerContext& context) {
  auto it = std::find_if(catalog.begin(), catalog.end(), [&](const ControllerFactory& f) { return f.name == entry.type; });
  if (it == catalog.end())
    throw ConfigError(s.file + ": controllers." + entry.name + ": unknown controller type '" + entry.type +
                      "'; registered: " + controller_names(catalog));
  auto defaults_source = std::make_shared<ConfigSource>();
  defaults_source->file = it->default_source;
  const YAML::Node defaults = controller_defaults(*it, context.preset);
  ConfigBlock block(entry.block, s.source, "controllers." + entry.name, defaults, defaults_source);
  block.get_string("type", entry.type);
  ConfiguredController cc{entry, it->create(), {}};
  if (!cc.controller) throw ConfigError(it->default_source + ": controller factory of '" + entry.type + "' returned null");
  try {
    const sim::WatchedCall watched(sim::RunWatch::configuring, s.limits.configure_deadline_s);
    cc.controller->configure(block, context);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(s.file + ": controllers." + entry.name + ": design failed: " + e.what());
  }
  // The true state goes only to instances that read it in their configuration, and only a type that declared
  // so up front may say that (sim::ClosedLoop hands every other controller a null true_state).
  if (cc.controller->reads_true_state() && !it->capabilities.reads_true_state)
    throw ConfigError(s.file + ": controllers." + entry.name + ": this configuration of '" + entry.type +
                      "' reads the true state, but its type does not declare capabilities.reads_true_state");
  cc.resolved_block = block.resolved();
  return cc;
}

}  // namespace

control::StateSpace plant_seen_by(const ControllerContext& context, const DesignReport& report) {
  const Eigen::Index n = context.plant.A.rows();
  return control::measured_plant(context.plant,
                                 report.reads_true_state ? Eigen::MatrixXd::Identity(n, n) : context.output_matrix);
}

LoopPoles closed_loop_poles(const ControllerContext& context, const DesignReport& report) {
  if (!report.state_space) throw ConfigError("closed_loop_poles: the design report has no state_space");
  const control::StateSpace plant = plant_seen_by(context, report);
  LoopPoles l;
  l.time_base = report.time_base;
  if (!report.time_base.discrete) {
    l.poles = control::sorted_eigenvalues(control::closed_loop_matrix(plant, *report.state_space));
    l.continuous_poles = l.poles;
    l.stability_measure = l.poles.size() ? l.poles.real().maxCoeff() : -std::numeric_limits<double>::infinity();
    l.stable = l.stability_measure < 0.0;
    return l;
  }
  const double T = report.time_base.period_s;
  if (!(T > 0.0) || !std::isfinite(T))
    throw ConfigError("design report: time_base discrete needs a positive, finite period_s, got " + std::to_string(T));
  l.poles = control::sorted_eigenvalues(control::discrete_closed_loop_matrix(plant, *report.state_space, T));
  l.continuous_poles.resize(l.poles.size());
  for (Eigen::Index i = 0; i < l.poles.size(); ++i) l.continuous_poles(i) = std::log(l.poles(i)) / T;
  l.stability_measure = l.poles.size() ? l.poles.cwiseAbs().maxCoeff() : 0.0;
  l.stable = l.stability_measure < 1.0;
  return l;
}

Experiment::Experiment(sim::Scenario scenario, Catalog catalog, ConfigureWhen when)
    : scenario_(std::make_unique<sim::Scenario>(std::move(scenario))), catalog_(std::move(catalog)) {
  model_ = std::make_unique<plant::CartPoleModel>(sim::load_plant(*scenario_));
  context_ = std::make_unique<ControllerContext>(make_context(*scenario_, *model_));
  if (when == ConfigureWhen::later) return;
  controllers_.reserve(scenario_->controllers.size());
  for (const auto& e : scenario_->controllers) controllers_.push_back(configure(e));
}

Experiment Experiment::plant_only(sim::Scenario scenario) {
  scenario.controllers.clear();
  return Experiment(std::move(scenario), {});
}

ConfiguredController Experiment::configure(const sim::ControllerEntry& entry) const {
  return configure_controller(*scenario_, entry, catalog_, *context_);
}

YAML::Node Experiment::resolved_with_controllers() const {
  YAML::Node resolved = YAML::Clone(scenario_->resolved);
  for (const auto& cc : controllers_) {
    resolved["controllers"][cc.entry.name] = YAML::Clone(cc.resolved_block);
    resolved["controllers"][cc.entry.name]["type"] = cc.entry.type;
  }
  return resolved;
}

YAML::Node Experiment::resolved_with(const std::vector<YAML::Node>& blocks) const {
  YAML::Node resolved = YAML::Clone(scenario_->resolved);
  for (std::size_t i = 0; i < scenario_->controllers.size() && i < blocks.size(); ++i) {
    if (!blocks[i] || blocks[i].IsNull()) continue;
    const sim::ControllerEntry& e = scenario_->controllers[i];
    resolved["controllers"][e.name] = YAML::Clone(blocks[i]);
    resolved["controllers"][e.name]["type"] = e.type;
  }
  return resolved;
}

std::string uncompensated_delays(const sim::Scenario& s) {
  auto ms = [](double v) { return fmt::format("{:g} ms", v * 1e3); };
  std::vector<std::string> parts;
  const sim::InputChain& c = s.input_chain;
  if (c.input_delay_max_s > c.input_delay_s)
    parts.push_back(ms(c.input_delay_s) + " to " + ms(c.input_delay_max_s) + " (jittered) input delay");
  else if (c.input_delay_s > 0.0)
    parts.push_back(ms(c.input_delay_s) + " input delay");
  if (c.computation_delay) parts.push_back("one-period (" + ms(s.control_period_s) + ") computation delay");
  for (std::size_t i = 0; i < s.sensors.delay_s.size() && i < s.sensors.outputs.size(); ++i)
    if (s.sensors.delay_s[i] > 0.0) parts.push_back(ms(s.sensors.delay_s[i]) + " measurement delay of " + s.sensors.outputs[i]);
  if (parts.empty()) return "";
  std::string text = "designed without compensating the ";
  for (std::size_t i = 0; i < parts.size(); ++i)
    text += (i == 0 ? "" : i + 1 == parts.size() ? " and the " : ", the ") + parts[i];
  return text + " (docs/plants.md)";
}

DesignReport watched_design_report(const Controller& controller, const sim::Scenario& scenario) {
  const sim::WatchedCall watched(sim::RunWatch::reporting, scenario.limits.configure_deadline_s);
  DesignReport r = controller.design_report();
  // The chain between controller and plant is the scenario's; a report that does not say it compensates it gets
  // a warning naming what it left out.
  if (!r.compensates_delays)
    if (std::string w = uncompensated_delays(scenario); !w.empty()) r.warnings.push_back(std::move(w));
  return r;
}

sim::RunResult Experiment::run(Controller& controller, const sim::Scenario& scenario, const plant::CartPoleModel& model) {
  sim::ClosedLoop loop(model, scenario, controller);
  return loop.run();
}

}  // namespace ipbench::engine
