#include "sim/app.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "control/hinf.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "sim/outputs.hpp"
#include "sim/plugin_loader.hpp"

namespace ipbench::sim {
namespace fs = std::filesystem;

namespace {

std::string yaml_text(const YAML::Node& node) {
  YAML::Emitter e;
  e << node;
  return std::string(e.c_str()) + "\n";
}

std::string controller_names(const std::vector<ControllerFactory>& catalog) {
  std::string s;
  for (const auto& f : catalog) s += (s.empty() ? "" : ", ") + f.name;
  return s;
}

}  // namespace

// Command-line plugins, then the scenario's; errors in the scenario's name the scenario file and key.
std::vector<ControllerFactory> scenario_catalog(const Scenario& s, const std::vector<std::string>& cli) {
  std::vector<ControllerFactory> catalog = controller_catalog(cli);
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

namespace {

// Recursively overlays `over` onto `base` (maps merge key by key, anything else replaces).
void deep_merge(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& cbase = base;
    if (kv.second.IsMap() && cbase[key] && cbase[key].IsMap())
      deep_merge(base[key], kv.second);
    else
      base[key] = YAML::Clone(kv.second);
  }
}

}  // namespace

YAML::Node controller_defaults(const ControllerFactory& factory, const std::string& preset) {
  YAML::Node defaults = YAML::Clone(load_yaml_string(factory.default_yaml, factory.default_source));
  if (!defaults.IsDefined() || defaults.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!defaults.IsMap()) throw ConfigError(factory.default_source + ":1: expected a mapping of default keys");
  const YAML::Node& cdef = defaults;
  if (cdef["by_preset"]) {
    const YAML::Node by_preset = YAML::Clone(cdef["by_preset"]);
    defaults.remove("by_preset");
    if (!by_preset.IsMap())
      throw ConfigError(factory.default_source + ":" + std::to_string(by_preset.Mark().line + 1) +
                        ": by_preset: expected a mapping of preset names to default overrides");
    const YAML::Node& cbp = by_preset;
    if (!preset.empty() && cbp[preset]) deep_merge(defaults, cbp[preset]);
  }
  return defaults;
}

ControllerContext make_context(const Scenario& s, const plant::CartPoleModel& model) {
  ControllerContext c;
  c.design_model = s.design_model;
  try {
    c.plant = s.design_model == "analytic" ? control::analytic_cartpole(model.parameters()) : model.linearize();
  } catch (const std::exception& e) {
    throw ConfigError(s.file + ": plant.design_model: cannot build the " + s.design_model + " model: " + e.what());
  }
  c.output_names = s.sensors.outputs;
  c.output_matrix = control::output_matrix(s.sensors.outputs);
  c.noise_std = s.sensors.noise_std;
  c.control_period_s = s.control_period_s;
  c.u_max_N = s.u_max_N;
  c.reference_preview_s = s.reference_preview_s;
  c.x_ref_preview_samples = preview_samples(s);
  c.preset = s.preset == "none" ? "" : s.preset;
  return c;
}

ConfiguredController configure_controller(const Scenario& s, const ControllerEntry& entry,
                                          const std::vector<ControllerFactory>& catalog,
                                          const ControllerContext& context) {
  auto it = std::find_if(catalog.begin(), catalog.end(), [&](const ControllerFactory& f) { return f.name == entry.type; });
  if (it == catalog.end())
    throw ConfigError(s.file + ": controllers." + entry.name + ": unknown controller type '" + entry.type +
                      "'; registered: " + controller_names(catalog));
  auto defaults_source = std::make_shared<ConfigSource>();
  defaults_source->file = it->default_source;
  const YAML::Node defaults = controller_defaults(*it, context.preset);
  ConfigBlock block(entry.block, s.source, "controllers." + entry.name, defaults, defaults_source);
  block.get_string("type", entry.type);
  ConfiguredController cc{entry, it->create(), context, {}};
  if (!cc.controller) throw ConfigError(it->default_source + ": controller factory of '" + entry.type + "' returned null");
  try {
    cc.controller->configure(block, context);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(s.file + ": controllers." + entry.name + ": design failed: " + e.what());
  }
  cc.resolved_block = block.resolved();
  return cc;
}

nlohmann::json design_json(const ConfiguredController& cc) {
  const DesignReport r = cc.controller->design_report();
  nlohmann::json j;
  j["controller"] = cc.entry.name;
  j["type"] = cc.entry.type;
  nlohmann::json gains = nlohmann::json::object();
  for (const auto& [name, m] : r.gains) gains[name] = matrix_json(m);
  j["gains"] = gains;
  nlohmann::json scalars = nlohmann::json::object();
  for (const auto& [name, v] : r.scalars) scalars[name] = v;
  j["scalars"] = scalars;
  j["design_model"] = cc.context.design_model;
  j["open_loop_poles"] = complex_json(control::sorted_eigenvalues(cc.context.plant.A));
  if (r.state_space) {
    const control::StateSpace& k = *r.state_space;
    j["state_space"] = {{"A", matrix_json(k.A)}, {"B", matrix_json(k.B)}, {"C", matrix_json(k.C)},
                        {"D", matrix_json(k.D)}};
    j["state_space_input"] = r.reads_true_state ? nlohmann::json(control::kStateNames)
                                                : nlohmann::json(cc.context.output_names);
    const control::StateSpace plant = plant_seen_by(cc.context, r);
    j["closed_loop_poles"] = complex_json(control::sorted_eigenvalues(control::closed_loop_matrix(plant, k)));
    // H-infinity norm from the cart force F (entering like u) to theta of that loop; null when it is unstable.
    const control::HinfNorm h = control::hinf_norm(control::disturbance_to_state(plant, k, 2));
    j["hinf_norm_F_to_theta"] = h.stable ? nlohmann::json(h.value) : nlohmann::json(nullptr);
    j["hinf_norm_F_to_theta_peak_rad_s"] = h.stable ? nlohmann::json(h.peak_frequency_rad_s) : nlohmann::json(nullptr);
  } else {
    j["state_space"] = nullptr;
    j["closed_loop_poles"] = nullptr;
    j["hinf_norm_F_to_theta"] = nullptr;
    j["hinf_norm_F_to_theta_peak_rad_s"] = nullptr;
  }
  j["warnings"] = r.warnings;
  // Controller-specific sections (kfmpc: parameters, rank_report, quadrature, ...), never replacing the above.
  if (r.details.IsMap())
    for (const auto& kv : r.details) {
      const std::string key = kv.first.as<std::string>();
      if (!j.contains(key)) j[key] = yaml_json(kv.second);
    }
  return j;
}

int command_list(const std::vector<std::string>& plugins, std::ostream& out) {
  for (const auto& f : controller_catalog(plugins)) out << f.name << "\n";
  return 0;
}

int command_run(const RunOptions& o, std::ostream& log) {
  const Scenario s = load_scenario(o.scenario_path, o.overrides);
  const auto catalog = scenario_catalog(s, o.plugins);
  const plant::CartPoleModel model = load_plant(s);
  const ControllerContext context = make_context(s, model);
  // Configure everything first: a bad block must fail before any run starts or any file is written.
  std::vector<ConfiguredController> configured;
  for (const auto& e : s.controllers) configured.push_back(configure_controller(s, e, catalog, context));

  const std::string out_dir = o.out_dir.empty() ? (fs::path("results") / s.name).string() : o.out_dir;
  YAML::Node resolved = YAML::Clone(s.resolved);
  nlohmann::json metrics = {{"scenario", s.name},
                            {"scenario_file", s.file},
                            {"description", s.description},
                            {"preset", s.preset},
                            {"seed", s.seed},
                            {"disturbance", s.disturbances.describe()},
                            {"reference", s.reference.describe()},
                            {"design_model", s.design_model},
                            {"controllers", nlohmann::json::object()}};
  std::vector<std::pair<std::string, std::string>> files;
  // Wall time changes on every run, so it goes to timing.csv (gitignored) and metrics.json stays reproducible.
  std::string timing_csv = "controller,step_cost_ns_median\n";
  const auto every = static_cast<std::size_t>(std::llround(s.trace_period_s / model.timestep_s()));
  bool any_failed = false;
  for (auto& cc : configured) {
    resolved["controllers"][cc.entry.name] = cc.resolved_block;
    resolved["controllers"][cc.entry.name]["type"] = cc.entry.type;
    ClosedLoop loop(model, s, *cc.controller);
    const RunResult r = loop.run();
    nlohmann::json m = metrics_json(r);
    m["type"] = cc.entry.type;
    const RunStatistics run_stats = cc.controller->run_statistics();
    if (!run_stats.empty()) {
      nlohmann::json stats = nlohmann::json::object();
      for (const auto& [name, v] : run_stats) stats[name] = v;
      m["controller_statistics"] = stats;
    }
    metrics["controllers"][cc.entry.name] = m;
    timing_csv += fmt::format("{},{}\n", cc.entry.name, r.metrics.step_cost_ns);
    files.emplace_back((fs::path(out_dir) / cc.entry.name / "trace.csv").string(), trace_csv(r, every));
    if (r.failure != FailureReason::none) {
      any_failed = true;
      log << fmt::format("{}: FAILED at t = {:.3f} s: {}\n", cc.entry.name, r.failure_time_s,
                         failure_reason_name(r.failure));
    } else {
      log << fmt::format("{}: max |theta| = {:.4f} rad, settling {}, max |u| = {:.3f} N\n", cc.entry.name,
                         r.metrics.max_abs_theta_rad,
                         r.metrics.settled ? fmt::format("{:.3f} s", r.metrics.settling_time_s) : "not settled",
                         r.metrics.max_abs_u_N);
    }
  }
  metrics["provenance"] = provenance_json();
  files.emplace_back((fs::path(out_dir) / "metrics.json").string(), metrics.dump(2) + "\n");
  files.emplace_back((fs::path(out_dir) / "timing.csv").string(), timing_csv);
  files.emplace_back((fs::path(out_dir) / "resolved_scenario.yaml").string(),
                     "# Resolved from " + s.file + " by ipbench run: every default filled in.\n" + yaml_text(resolved));
  for (const auto& [path, content] : files) write_file_atomic(path, content);
  log << "wrote " << out_dir << "/metrics.json\n";
  return any_failed ? 1 : 0;
}

int command_linearize(const std::string& model_path, const ScenarioOverrides& overrides, bool json, std::ostream& out) {
  YAML::Node root(YAML::NodeType::Map);
  root["plant"]["model"] = model_path.empty() ? std::string("builtin") : model_path;
  auto source = std::make_shared<ConfigSource>();
  source->file = model_path.empty() ? "<builtin model>" : model_path;
  ScenarioOverrides o = overrides;
  o.require_controllers = false;
  const Scenario s = parse_scenario(root, source, o);
  const plant::CartPoleModel model = load_plant(s);
  const control::CartPoleParameters p = model.parameters();
  const control::StateSpace analytic = control::analytic_cartpole(p);
  const control::StateSpace numeric = model.linearize();
  nlohmann::json j = {
      {"state_order", control::kStateNames},
      {"preset", s.preset},
      {"parameters",
       {{"cart_mass_kg", p.cart_mass_kg}, {"pole_mass_kg", p.pole_mass_kg}, {"pole_inertia_kgm2", p.pole_inertia_kgm2},
        {"pole_com_length_m", p.pole_com_length_m}, {"cart_damping_Nspm", p.cart_damping_Nspm},
        {"gravity_mps2", p.gravity_mps2}}},
      {"analytic", {{"A", matrix_json(analytic.A)}, {"B", matrix_json(analytic.B)},
                    {"poles", complex_json(control::sorted_eigenvalues(analytic.A))}}},
      {"mujoco", {{"A", matrix_json(numeric.A)}, {"B", matrix_json(numeric.B)},
                  {"poles", complex_json(control::sorted_eigenvalues(numeric.A))}}}};
  if (json) {
    out << j.dump(2) << "\n";
  } else {
    Eigen::IOFormat fmt(6, 0, "  ", "\n", "  [", "]");
    out << "analytic A:\n" << analytic.A.format(fmt) << "\nanalytic B:\n" << analytic.B.transpose().format(fmt)
        << "\nmujoco A:\n" << numeric.A.format(fmt) << "\nmujoco B:\n" << numeric.B.transpose().format(fmt) << "\n";
  }
  return 0;
}

int command_design(const RunOptions& o, const std::string& controller, bool json, std::ostream& out) {
  RunOptions opt = o;
  opt.overrides.controllers = {controller};
  const Scenario s = load_scenario(opt.scenario_path, opt.overrides);
  const auto catalog = scenario_catalog(s, opt.plugins);
  const plant::CartPoleModel model = load_plant(s);
  const ControllerContext context = make_context(s, model);
  const ConfiguredController cc = configure_controller(s, s.controllers.front(), catalog, context);
  const nlohmann::json j = design_json(cc);
  if (json) {
    out << j.dump(2) << "\n";
  } else {
    out << "controller " << cc.entry.name << " (" << cc.entry.type << ")\n";
    for (const auto& [k, v] : j["gains"].items()) out << "  " << k << " = " << v.dump() << "\n";
    out << "  closed-loop poles: " << j["closed_loop_poles"].dump() << "\n";
    for (const auto& w : j["warnings"]) out << "  warning: " << w.get<std::string>() << "\n";
  }
  return 0;
}

control::StateSpace plant_seen_by(const ControllerContext& context, const DesignReport& report) {
  control::StateSpace plant = context.plant;
  plant.C = report.reads_true_state ? Eigen::MatrixXd::Identity(4, 4) : context.output_matrix;
  plant.D = Eigen::MatrixXd::Zero(plant.C.rows(), 1);
  return plant;
}

}  // namespace ipbench::sim
