#include "sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "control/linear_model.hpp"
#include "scenario_defaults_yaml.hpp"
#include "sim/simulation.hpp"

namespace ipbench::sim {
namespace fs = std::filesystem;

namespace {

constexpr const char* kDefaultsFile = "src/sim/scenario_defaults.yaml";

std::string resolve_path(const std::string& path, const std::string& scenario_file) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  const fs::path base = fs::path(scenario_file).parent_path();
  const fs::path candidate = base / path;
  // Paths are relative to the scenario's folder; fall back to the working directory for convenience.
  if (fs::exists(candidate) || !fs::exists(path)) return candidate.lexically_normal().string();
  return path;
}

void parse_plant(ConfigBlock plant_block, const ScenarioOverrides& overrides, Scenario& s) {
  const std::string model = plant_block.get_string("model");
  s.builtin_model = model == "builtin";
  s.plant.model_path = s.builtin_model ? plant::builtin_model_path() : resolve_path(model, s.file);
  if (!s.builtin_model && !fs::exists(s.plant.model_path))
    plant_block.fail("model", "'builtin' or the path of an existing MJCF file (relative to the scenario)");
  // A computed default (~ in scenario_defaults.yaml): a custom MJCF keeps its own values unless asked.
  std::string preset =
      plant_block.get_string("preset", s.builtin_model ? "paper" : "none", {"paper", "ctms", "ip02", "none"});
  if (overrides.preset) preset = *overrides.preset;
  s.preset = preset;
  // The lab preset is a model of its own (the IP02's MJCF, driven in volts), not parameters of the built-in one.
  const bool lab = preset == "ip02";
  if (lab) {
    if (!s.builtin_model)
      plant_block.fail("model", "builtin with plant.preset ip02 (the preset brings its own MJCF, models/quanser_ip02.xml)");
    s.builtin_model = false;
    s.plant.model_path = plant::ip02_model_path();
  }
  control::CartPoleParameters base;
  bool have_base = false;
  if (preset != "none") {
    base = plant::preset_parameters(preset);
    have_base = true;
  }
  auto param = [&](const char* key, double preset_value, std::optional<double>& out, Range range) {
    if (plant_block.has(key))
      out = plant_block.get_double(key, range);
    else if (have_base)
      out = plant_block.get_double(key, preset_value, range);
  };
  param("cart_mass_kg", base.cart_mass_kg, s.plant.cart_mass_kg, Range::positive().finite());
  param("pole_mass_kg", base.pole_mass_kg, s.plant.pole_mass_kg, Range::positive().finite());
  param("pole_inertia_kgm2", base.pole_inertia_kgm2, s.plant.pole_inertia_kgm2, Range::positive().finite());
  param("pole_com_length_m", base.pole_com_length_m, s.plant.pole_com_length_m, Range::positive().finite());
  param("cart_damping_Nspm", base.cart_damping_Nspm, s.plant.cart_damping_Nspm, Range::non_negative().finite());
  param("gravity_mps2", base.gravity_mps2, s.plant.gravity_mps2, Range::non_negative().finite());
  s.plant.slide_joint = plant_block.get_string("slide_joint");
  s.plant.hinge_joint = plant_block.get_string("hinge_joint");
  // ~ (null, the default): no actuator, u is a generalized force on the slide dof; the IP02 preset's is its motor.
  const YAML::Node actuator = plant_block.raw("actuator");
  if (actuator.IsDefined() && !actuator.IsNull()) {
    s.plant.actuator = plant_block.get_string("actuator");
    if (s.plant.actuator->empty()) plant_block.fail("actuator", "the name of an actuator of the MJCF, or ~ for none");
  } else if (lab) {
    s.plant.actuator = "motor";
    plant_block.resolved()["actuator"] = "motor";
  } else {
    plant_block.resolved()["actuator"] = YAML::Node(YAML::NodeType::Null);
  }
  // What u is, and its unit (~: N for a force, V for the IP02 preset; a user's actuator names its own).
  s.plant.input = plant_block.get_string("input", lab ? "actuator" : "force", {"force", "actuator"});
  if (s.plant.input == "actuator" && !s.plant.actuator)
    plant_block.fail("input", "force, or actuator with plant.actuator naming the MJCF actuator whose ctrl u is");
  const YAML::Node unit = plant_block.raw("input_unit");
  if (unit.IsDefined() && !unit.IsNull()) {
    s.input_unit = plant_block.get_string("input_unit");
    if (s.plant.input == "force" && s.input_unit != "N")
      plant_block.fail("input_unit", "N (or ~) with plant.input: force");
    if (s.input_unit.empty() || s.input_unit.size() > 16 ||
        s.input_unit.find_first_of(" ,\"\n") != std::string::npos)
      plant_block.fail("input_unit", "a short unit name without spaces or commas, e.g. V");
  } else if (s.plant.input == "force") {
    s.input_unit = "N";
    plant_block.resolved()["input_unit"] = "N";
  } else if (lab) {
    s.input_unit = "V";
    plant_block.resolved()["input_unit"] = "V";
  } else {
    plant_block.fail("input_unit", "the unit of the actuator's ctrl with plant.input: actuator (e.g. V)");
  }
  // Dry friction and hinge damping, MuJoCo's frictionloss and damping of the joints (~: the MJCF's).
  auto optional_param = [&](const char* key, std::optional<double>& out) {
    const YAML::Node n = plant_block.raw(key);
    if (n.IsDefined() && !n.IsNull())
      out = plant_block.get_double(key, Range::non_negative().finite());
    else
      plant_block.resolved()[key] = YAML::Node(YAML::NodeType::Null);
  };
  optional_param("cart_friction_N", s.plant.cart_friction_N);
  optional_param("hinge_friction_Nm", s.plant.hinge_friction_Nm);
  optional_param("hinge_damping_Nmsprad", s.plant.hinge_damping_Nmsprad);
  // Factors on the motor behind plant.actuator (the IP02's): they need one, found here with the key's line; whether
  // the actuator is a DC motor (fixed gain, affine bias) is the model's to say when it is loaded.
  s.plant.motor_resistance_factor = plant_block.get_double("motor_resistance_factor", Range::positive().finite());
  s.plant.motor_constant_factor = plant_block.get_double("motor_constant_factor", Range::positive().finite());
  const std::pair<const char*, double> factors[] = {{"motor_resistance_factor", s.plant.motor_resistance_factor},
                                                    {"motor_constant_factor", s.plant.motor_constant_factor}};
  for (const auto& [key, value] : factors)
    if (value != 1.0 && !s.plant.actuator)
      plant_block.fail(key, "1 without plant.actuator: it scales the motor behind the actuator (e.g. plant.preset ip02), "
                            "and u drives none here");
  s.plant.hinge_sign = plant_block.get_int("hinge_sign", Range::closed(-1, 1));
  if (s.plant.hinge_sign == 0) plant_block.fail("hinge_sign", "+1 or -1");
  s.plant.timestep_s = plant_block.get_double("timestep_s", Range::closed(1e-6, 0.1));
  s.plant.integrator = plant_block.get_string("integrator", std::vector<std::string>{"RK4", "Euler"});
  const std::string design = plant_block.get_string("design_model", {"auto", "analytic", "mujoco"});
  s.design_model = design == "auto" ? (s.builtin_model ? "analytic" : "mujoco") : design;
  if (s.design_model == "analytic" && s.plant.input == "actuator")
    plant_block.fail("design_model", "mujoco (or auto) with plant.input: actuator: the analytic model knows only a force "
                     "on the cart, not the actuator's gain and back-EMF");
  if (s.design_model == "analytic" && lab)
    plant_block.fail("design_model", "mujoco (or auto) with plant.preset ip02 (its motor and rotor inertia are in the MJCF)");
  ConfigBlock init = plant_block.child("initial_state");
  for (int i = 0; i < control::kStateSize; ++i)
    s.initial_state[i] = init.get_double(std::string(control::kStateNames[i]), Range::any_finite());
  init.finish();
  plant_block.finish();
}

// A delay of the signal chain [s] (read with or without a fallback): at most the longest run (3600 s) and a whole
// number of physics steps, within 1e-9 of one; refused otherwise, as control.period_s is, never rounded silently.
double whole_step_delay(ConfigBlock& b, const std::string& key, double timestep_s, const double* fallback = nullptr) {
  const Range range = Range::closed(0.0, 3600.0);
  const double d = fallback ? b.get_double(key, *fallback, range) : b.get_double(key, range);
  const double steps = d / timestep_s;
  if (std::abs(steps - std::round(steps)) > 1e-9 * std::max(1.0, steps))
    b.fail(key, "a whole number of plant.timestep_s = " + std::to_string(timestep_s) + " s");
  return d;
}

void parse_sensors(ConfigBlock b, Scenario& s) {
  SensorOptions& so = s.sensors;
  so.outputs = b.get_string_list("outputs", {}, {"x", "x_dot", "theta", "theta_dot"});
  if (so.outputs.empty()) b.fail("outputs", "at least one of x, x_dot, theta, theta_dot");
  for (size_t i = 0; i < so.outputs.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (so.outputs[i] == so.outputs[j]) b.fail("outputs", "each output at most once");
  ConfigBlock fsb = b.child("full_scale");
  so.full_scale.clear();
  for (const auto& o : so.outputs) so.full_scale.push_back(fsb.get_double(o, Range::positive().finite()));
  fsb.finish();
  // Both have defaults; what matters is which one the user gave.
  const bool has_percent = b.user_has("noise_percent"), has_std = b.user_has("noise_std");
  if (has_percent && has_std) b.fail("noise_std", "either noise_percent or noise_std, not both");
  so.noise_std.assign(so.outputs.size(), 0.0);
  if (has_std) {
    ConfigBlock nb = b.child("noise_std");
    for (size_t i = 0; i < so.outputs.size(); ++i)
      so.noise_std[i] = nb.get_double(so.outputs[i], Range::non_negative().finite());
    nb.finish();
  } else {
    so.noise_percent = b.get_double("noise_percent", Range::closed(0.0, 1000.0));
    for (size_t i = 0; i < so.outputs.size(); ++i) so.noise_std[i] = *so.noise_percent / 100.0 * so.full_scale[i];
  }
  // Between plant and controller (docs/plants.md): per output a measurement delay and a quantization step.
  ConfigBlock db = b.child("delay_s");
  so.delay_s.clear();
  for (const auto& o : so.outputs) so.delay_s.push_back(whole_step_delay(db, o, *s.plant.timestep_s));
  db.finish();
  ConfigBlock rb = b.child("resolution");
  so.resolution.clear();
  for (const auto& o : so.outputs) so.resolution.push_back(rb.get_double(o, Range::non_negative().finite()));
  rb.finish();
  b.finish();
}

// defaults: the `reference:` block of scenario_defaults.yaml (`type`, then the optional keys of each type).
void parse_reference(ConfigBlock b, YAML::Node defaults, Reference& r) {
  const std::string type = b.get_string("type", {"constant", "step", "sine", "square"});
  b.use_defaults(defaults[type], scenario_defaults_source());
  const Range finite = Range::any_finite();
  r = Reference{};
  if (type == "constant") {
    r.type = Reference::Type::constant;
    r.x_m = b.get_double("x_m", finite);
  } else if (type == "step") {
    r.type = Reference::Type::step;
    r.x_m = b.get_double("x_m", finite);
    r.initial_m = b.get_double("initial_m", finite);
    r.start_s = b.get_double("start_s", Range::non_negative().finite());
  } else {
    r.type = type == "sine" ? Reference::Type::sine : Reference::Type::square;
    r.amplitude_m = b.get_double("amplitude_m", Range::non_negative().finite());
    r.frequency_Hz = b.get_double("frequency_Hz", Range::positive().finite());
    r.offset_m = b.get_double("offset_m", finite);
    r.phase_rad = b.get_double("phase_rad", finite);
    r.start_s = b.get_double("start_s", Range::non_negative().finite());
  }
  b.finish();
}

// The harness's memory for one run is sized before anything runs: a run whose trace would not fit
// control.trace_memory_MiB is bad input (one line naming duration_s, plant.timestep_s and the limit), not an
// allocation of terabytes, nor a run that fails late as the controller's fault.
void check_run_memory(const ConfigBlock& top, const Scenario& s) {
  const std::size_t rows = run_steps(s.duration_s, *s.plant.timestep_s);
  const double need_MiB = static_cast<double>(run_memory_bytes(s)) / 1048576.0;
  if (need_MiB <= s.limits.trace_memory_MiB) return;
  auto num = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  std::ostringstream m;
  m.setf(std::ios::fixed);
  m.precision(0);
  m << top.where("duration_s") << ": " << num(s.duration_s) << " s at plant.timestep_s = " << num(*s.plant.timestep_s)
    << " s is " << rows << " trace rows; their trace and metrics need " << std::ceil(need_MiB)
    << " MiB, over control.trace_memory_MiB = " << num(s.limits.trace_memory_MiB)
    << " MiB (shorten duration_s, raise plant.timestep_s or raise control.trace_memory_MiB)";
  throw ConfigError(m.str());
}

}  // namespace

double Reference::at(double t) const {
  switch (type) {
    case Type::constant:
      return x_m;
    case Type::step:
      return t < start_s ? initial_m : x_m;
    case Type::sine:
      return t < start_s ? offset_m : offset_m + amplitude_m * std::sin(2.0 * M_PI * frequency_Hz * (t - start_s) + phase_rad);
    case Type::square: {
      if (t < start_s) return offset_m;
      // Sign of the sine, +amplitude on the first half period; the phase of the cycle from the elapsed cycles.
      const double cycles = frequency_Hz * (t - start_s) + phase_rad / (2.0 * M_PI);
      const double frac = cycles - std::floor(cycles);
      return offset_m + (frac < 0.5 ? amplitude_m : -amplitude_m);
    }
  }
  return 0.0;
}

std::string Reference::describe() const {
  auto n = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  switch (type) {
    case Type::constant:
      return "constant x_ref = " + n(x_m) + " m";
    case Type::step:
      return "step from " + n(initial_m) + " m to " + n(x_m) + " m at t = " + n(start_s) + " s";
    case Type::sine:
      return "sine " + n(offset_m) + " + " + n(amplitude_m) + " sin(2 pi " + n(frequency_Hz) + " (t - " + n(start_s) +
             ") + " + n(phase_rad) + ") m";
    case Type::square:
      return "square wave " + n(offset_m) + " +/- " + n(amplitude_m) + " m at " + n(frequency_Hz) + " Hz from t = " +
             n(start_s) + " s";
  }
  return "";
}

YAML::Node scenario_defaults() { return load_yaml_string(scenario_defaults_yaml, kDefaultsFile); }

std::shared_ptr<const ConfigSource> scenario_defaults_source() {
  static const auto source = std::make_shared<const ConfigSource>(ConfigSource{kDefaultsFile, {}});
  return source;
}

const char* scenario_defaults_text() { return scenario_defaults_yaml; }

namespace {

// --tuned: the tuned block replaces the file's block of each controller the scenario runs (listed in the file or
// chosen with --controller); --set still applies on top.
void apply_tuned(YAML::Node& root, const TunedBlocks& tuned, const std::vector<std::string>& chosen) {
  if (!root.IsMap()) return;
  for (const auto& [name, block] : tuned.blocks) {
    const YAML::Node& croot = root;
    const bool listed = croot["controllers"] && croot["controllers"].IsMap() && croot["controllers"][name];
    const bool wanted = std::find(chosen.begin(), chosen.end(), name) != chosen.end();
    if (!listed && !wanted) continue;
    if (!croot["controllers"] || !croot["controllers"].IsMap()) root["controllers"] = YAML::Node(YAML::NodeType::Map);
    root["controllers"][name] = YAML::Clone(block);
  }
}

}  // namespace

Scenario parse_scenario(YAML::Node root, std::shared_ptr<ConfigSource> source, const ScenarioOverrides& overrides) {
  if (overrides.tuned) apply_tuned(root, *overrides.tuned, overrides.controllers);
  for (const auto& a : overrides.set) apply_override(root, a, *source);
  Scenario s;
  s.source = source;
  s.file = source->file;
  if (!root.IsMap()) throw ConfigError(source->file + ":1: expected a mapping of scenario keys at the top level");
  YAML::Node defaults = scenario_defaults();
  ConfigBlock top(root, source, "", defaults, scenario_defaults_source());
  s.name = top.get_string("name", fs::path(s.file).stem().string());  // computed default: the file's name
  s.description = top.get_string("description");
  s.duration_s = top.get_double("duration_s", Range{0.0, 3600.0, true});
  s.seed = static_cast<std::uint64_t>(top.get_int("seed", Range::non_negative()));
  parse_plant(top.child("plant"), overrides, s);

  ConfigBlock control_block = top.child("control");
  s.control_period_s = control_block.get_double("period_s", Range::positive().finite());
  const double steps_per_control = s.control_period_s / *s.plant.timestep_s;
  if (std::abs(steps_per_control - std::round(steps_per_control)) > 1e-9 * steps_per_control ||
      std::round(steps_per_control) < 1)
    control_block.fail("period_s", "a whole multiple of plant.timestep_s = " + std::to_string(*s.plant.timestep_s));
  if (control_block.user_has("u_max_N"))
    control_block.fail("u_max_N", "control.u_max: the key was renamed, its value is in the input's unit (plant.input_unit, "
                                  "N or V)");
  s.u_max_N = control_block.get_double("u_max", Range::positive().allowing_infinity());  // .inf: unsaturated
  s.reference_preview_s = control_block.get_double("reference_preview_s", Range::closed(0.0, 60.0));  // 0: no preview
  s.limits.step_deadline_s = control_block.get_double("step_deadline_s", Range::positive().allowing_infinity());
  s.limits.run_deadline_s = control_block.get_double("run_deadline_s", Range::positive().allowing_infinity());
  s.limits.configure_deadline_s = control_block.get_double("configure_deadline_s", Range::positive().allowing_infinity());
  s.limits.worker_memory_MiB = control_block.get_double("worker_memory_MiB", Range{16.0, 1e9}.finite());
  s.limits.trace_memory_MiB = control_block.get_double("trace_memory_MiB", Range{1.0, 1e9}.finite());
  // Between controller and plant (docs/plants.md): transport delay of u, its jitter, and the computation delay.
  s.input_chain.input_delay_s = whole_step_delay(control_block, "input_delay_s", *s.plant.timestep_s);
  s.input_chain.input_delay_max_s =  // a computed default (~): input_delay_s, no jitter
      whole_step_delay(control_block, "input_delay_max_s", *s.plant.timestep_s, &s.input_chain.input_delay_s);
  if (s.input_chain.input_delay_max_s < s.input_chain.input_delay_s)
    control_block.fail("input_delay_max_s", "at least control.input_delay_s = " + std::to_string(s.input_chain.input_delay_s) + " s (or ~ for no jitter)");
  s.input_chain.computation_delay = control_block.get_bool("computation_delay", false);
  // The actuator's first-order lag, after saturation and the delays: any time constant (not whole steps), as the
  // lag is integrated exactly per physics step (docs/plants.md).
  s.input_chain.actuator_lag_s = control_block.get_double("actuator_lag_s", Range::non_negative().finite());
  control_block.finish();

  parse_sensors(top.child("sensors"), s);
  check_run_memory(top, s);
  s.disturbances = DisturbanceSet::parse(top.child_list("disturbances"), s.duration_s);
  // Drawn once per scenario: every controller meets the same stochastic force and pulse trains.
  s.disturbances.prepare(s.seed, s.duration_s);

  ConfigBlock fail_block = top.child("failure");
  s.failure.max_abs_theta_rad = fail_block.get_double("max_abs_theta_rad", Range{0.0, M_PI, true});
  s.failure.rail_margin_m = fail_block.get_double("rail_margin_m", Range::non_negative().finite());
  fail_block.finish();

  ConfigBlock metric_block = top.child("metrics");
  s.metrics.band_fraction = metric_block.get_double("band_fraction", Range{0.0, 1.0, true});
  s.metrics.band_floor_rad = metric_block.get_double("band_floor_rad", Range::non_negative().finite());
  s.metrics.steady_window_s = metric_block.get_double("steady_window_s", Range::positive().finite());
  if (s.metrics.steady_window_s > s.duration_s) metric_block.fail("steady_window_s", "at most duration_s");
  metric_block.finish();

  parse_reference(top.child("reference"), defaults["reference"], s.reference);

  ConfigBlock out_block = top.child("output");
  // A computed default: one row per control period.
  s.trace_period_s = out_block.get_double("trace_period_s", s.control_period_s, Range::positive().finite());
  out_block.finish();

  for (const auto& p : top.get_string_list("plugins", {})) s.plugins.push_back(resolve_path(p, s.file));
  s.render = top.raw("render");  // video settings: validated by `ipbench render`, ignored by the other commands
  s.tuning = top.raw("tuning");  // the objective of `ipbench tune` (src/tune), ignored by the other commands

  // controllers: a mapping instance-name -> block (optional `type`, default the instance name).
  YAML::Node cnode = top.raw("controllers");
  const YAML::Node& cconst = cnode;
  if (cconst.IsDefined() && !cconst.IsNull()) {
    if (!cconst.IsMap())
      throw ConfigError(s.file + ":" + std::to_string(cconst.Mark().line + 1) +
                        ": controllers: expected a mapping of controller names to their blocks (e.g. lqr: {})");
    for (const auto& kv : cconst) {
      ControllerEntry e;
      e.name = kv.first.as<std::string>();
      const YAML::Node block = kv.second;
      if (block.IsDefined() && !block.IsNull() && !block.IsMap())
        throw ConfigError(s.file + ":" + std::to_string(kv.second.Mark().line + 1) + ": controllers." + e.name +
                          ": expected a mapping of the controller's keys (or {} for its defaults)");
      e.type = e.name;
      if (block.IsMap() && block["type"]) {
        if (!block["type"].IsScalar())
          throw ConfigError(s.file + ":" + std::to_string(block["type"].Mark().line + 1) + ": controllers." + e.name +
                            ".type: expected a registered controller name");
        e.type = block["type"].Scalar();
      }
      e.block = block;
      s.controllers.push_back(std::move(e));
    }
  }
  if (!overrides.controllers.empty()) {
    std::vector<ControllerEntry> chosen;
    for (const auto& want : overrides.controllers) {
      auto it = std::find_if(s.controllers.begin(), s.controllers.end(),
                             [&](const ControllerEntry& e) { return e.name == want; });
      chosen.push_back(it != s.controllers.end() ? *it : ControllerEntry{want, want, YAML::Node()});
    }
    s.controllers = std::move(chosen);
  }
  if (s.controllers.empty() && overrides.require_controllers)
    throw ConfigError(s.file + ": controllers: expected at least one controller (in the file or with --controller)");
  top.finish();
  s.resolved = top.resolved();
  s.resolved["plant"]["preset"] = s.preset;  // --preset replaces the file's value after it was read
  if (overrides.tuned) {
    if (overrides.tuned->preset != s.preset)
      throw ConfigError("--tuned " + overrides.tuned->dir + ": its controllers were tuned for plant preset '" +
                        overrides.tuned->preset + "', this scenario runs preset '" + s.preset + "' (tune again with --preset " +
                        s.preset + ")");
    s.tuned_from = overrides.tuned->dir;
  }
  return s;
}

int preview_samples(const Scenario& s) {
  if (!(s.reference_preview_s > 0.0)) return 0;
  return static_cast<int>(std::ceil(s.reference_preview_s / s.control_period_s - 1e-9)) + 1;
}

Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides) {
  auto source = std::make_shared<ConfigSource>();
  source->file = path;
  YAML::Node root = load_yaml_file(path);
  return parse_scenario(root, source, overrides);
}

plant::CartPoleModel load_plant(const Scenario& s) {
  try {
    return plant::CartPoleModel::load(s.plant);
  } catch (const plant::PlantError& e) {
    throw ConfigError(s.file + ": plant: " + e.what());
  }
}

double effective_u_max_N(const Scenario& s, const plant::CartPoleModel& model) {
  return std::min(s.u_max_N, model.actuator_u_max());
}

}  // namespace ipbench::sim
