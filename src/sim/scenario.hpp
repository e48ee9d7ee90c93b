#pragma once
// A scenario: plant, sensors, disturbances, failure limits, metric options and the controllers to run.
// Parsed from YAML over the defaults in src/sim/scenario_defaults.yaml (embedded; the one place they live) and
// echoed back with every default filled in (resolved YAML) beside each run's results. The initialisers below are
// neutral placeholders, never defaults.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "api/config.hpp"
#include "plant/cartpole_plant.hpp"
#include "sim/disturbance.hpp"

namespace ipbench::sim {

/// Failure detection: any of these ends a run with a reason.
struct FailureLimits {
  double max_abs_theta_rad = 0.0;  ///< the pole has fallen beyond recovery [rad]
  double rail_margin_m = 0.0;      ///< failed when the cart comes this close to a rail end [m]
};

/// Options of the response metrics (definitions in docs/metrics.md).
struct MetricOptions {
  double band_fraction = 0.0;     ///< settling band as a fraction of the peak |theta|
  double band_floor_rad = 0.0;    ///< absolute floor of the settling band [rad]
  double steady_window_s = 0.0;   ///< steady-state error: mean over the last this many seconds
};

/// One controller to run: the instance name (metrics key, folder) and the registered type.
struct ControllerEntry {
  std::string name;
  std::string type;
  YAML::Node block;  ///< user YAML of the controller (may be null)
};

/// Sensor model: which states are measured and the Gaussian noise on each.
struct SensorOptions {
  std::vector<std::string> outputs;
  std::vector<double> noise_std;   ///< absolute std per output (resolved from percent when given that way)
  std::optional<double> noise_percent;
  std::vector<double> full_scale;  ///< per output, the scale that noise_percent refers to
  std::vector<double> delay_s;     ///< per output, measurement delay (sensors.delay_s), a whole number of physics steps [s]
  std::vector<double> resolution;  ///< per output, quantization step in the output's unit (sensors.resolution; 0 = none)
};

/// What happens to u between the controller and the plant (docs/plants.md "Between controller and plant"):
/// control.input_delay_s, input_delay_max_s, computation_delay, actuator_lag_s. Delays are whole numbers of physics
/// steps; the lag is any time constant.
struct InputChain {
  double input_delay_s = 0.0;      ///< transport delay of the applied u [s]
  double input_delay_max_s = 0.0;  ///< with jitter, each tick's delay is drawn in [input_delay_s, this] [s]; = input_delay_s: none
  bool computation_delay = false;  ///< u computed from y at t_k is applied at t_k + control.period_s (adds to the delay)
  /// Time constant tau of the first-order actuator lag a' = (u - a) / tau after saturation and delays [s]; 0: none.
  double actuator_lag_s = 0.0;
  /// Whether u reaches the plant later than it is computed (any delay above; the lag is not a delay).
  bool delayed() const { return input_delay_max_s > 0.0 || computation_delay; }
  /// Whether the plant gets the lagged u (control.actuator_lag_s > 0).
  bool lagged() const { return actuator_lag_s > 0.0; }
};

/// Cart position reference r(t) [m] (`reference:` in a scenario). constant: r = x_m; step: initial_m before
/// start_s, x_m from then on; sine: offset_m + amplitude_m sin(2 pi frequency_Hz (t - start_s) + phase_rad) from
/// start_s (offset_m before); square: offset_m + amplitude_m sign(sin(...)) from start_s, +amplitude first.
struct Reference {
  enum class Type { constant, step, sine, square };
  Type type = Type::constant;
  double x_m = 0.0;
  double initial_m = 0.0;
  double start_s = 0.0;
  double amplitude_m = 0.0;
  double offset_m = 0.0;
  double frequency_Hz = 0.0;
  double phase_rad = 0.0;
  /// r(t) [m]; no allocation (called every control tick).
  double at(double t_s) const;
  /// One line for metrics.json, e.g. "step from 0 m to 0.2 m at t = 1 s".
  std::string describe() const;
};

/// What a worker process may spend on one controller (scenario `control.*_deadline_s`, `worker_memory_MiB`);
/// enforced only with process isolation: a worker over a limit is stopped and the run fails. `trace_memory_MiB`
/// bounds the harness's own memory for a run instead, checked at load in every mode.
struct WorkerLimits {
  double step_deadline_s = 1.0;        ///< wall clock of one compute() call [s]
  double run_deadline_s = 600.0;       ///< wall clock of one closed-loop run [s]
  double configure_deadline_s = 120.0; ///< wall clock of one configure() [s]
  double worker_memory_MiB = 4096.0;   ///< address space a worker may add to what it starts with, for the controller [MiB]
  /// The harness's memory for one run (trace and metrics, sim::run_memory_bytes) [MiB]: checked when the scenario is
  /// loaded, and added to a worker's limit for the run (sim::grant_run_memory), beside worker_memory_MiB.
  double trace_memory_MiB = 2048.0;
};

struct Scenario {
  std::string file;         ///< path it was read from
  std::string name;
  std::string description;
  double duration_s = 0.0;
  std::uint64_t seed = 0;
  plant::PlantOptions plant;
  bool builtin_model = true;
  std::string preset;        ///< "paper", "ctms", "ip02" or "none"
  std::string input_unit = "N";  ///< unit of u (plant.input_unit): N for a force, the actuator's (V) otherwise
  std::string design_model;  ///< "analytic" or "mujoco" (resolved from "auto")
  std::array<double, 4> initial_state{0, 0, 0, 0};
  double control_period_s = 0.0;
  double u_max_N = 0.0;      ///< control.u_max, inf when unsaturated (effective_u_max_N adds the actuator's bound)
  double reference_preview_s = 0.0;  ///< how far ahead controllers see r(t) [s] (0 = only r(t) itself)
  WorkerLimits limits;
  InputChain input_chain;    ///< control.input_delay_s, input_delay_max_s, computation_delay, actuator_lag_s
  SensorOptions sensors;
  DisturbanceSet disturbances;
  FailureLimits failure;
  MetricOptions metrics;
  Reference reference;       ///< cart position reference r(t)
  double trace_period_s = 0.0;
  std::vector<ControllerEntry> controllers;
  std::vector<std::string> plugins;  ///< shared libraries, paths resolved against the scenario's folder
  YAML::Node render;         ///< the optional `render:` block, read only by `ipbench render` (src/render)
  YAML::Node tuning;         ///< the optional `tuning:` block, read only by `ipbench tune` (src/tune)
  std::string tuned_from;    ///< --tuned DIR the controller blocks came from ("" for none)
  std::shared_ptr<ConfigSource> source;
  YAML::Node resolved;       ///< the scenario with all defaults (controllers' blocks are added by the runner)
};

/// Controller blocks written by `ipbench tune` (DIR/<name>.yaml) and the preset they were tuned for; read by the
/// command layer (commands/tuned_inputs.hpp).
struct TunedBlocks {
  std::string dir;
  std::string preset;   ///< plant.preset of DIR/resolved_scenario.yaml
  std::string scenario; ///< the scenario name they were tuned on
  std::vector<std::pair<std::string, YAML::Node>> blocks;  ///< by controller name, sorted
};

/// Command-line adjustments applied on top of the file.
struct ScenarioOverrides {
  std::vector<std::string> set;          ///< "a.b=VALUE" assignments
  std::optional<std::string> preset;     ///< --preset
  std::vector<std::string> controllers;  ///< --controller: run only these (added with defaults if absent)
  bool require_controllers = true;       ///< false for commands that only need the plant
  /// --tuned DIR: these blocks replace the file's blocks of the controllers the scenario runs (before --set).
  std::shared_ptr<const TunedBlocks> tuned;
};

/// The embedded src/sim/scenario_defaults.yaml, the defaults of every scenario key (parsed afresh on each call).
YAML::Node scenario_defaults();
/// Where scenario_defaults() came from, for messages about a default.
std::shared_ptr<const ConfigSource> scenario_defaults_source();
/// The text of src/sim/scenario_defaults.yaml as embedded into the binary.
const char* scenario_defaults_text();

/// Samples of the reference preview: r(t + k T) for k = 0 .. n - 1 covers reference_preview_s (0 without preview).
int preview_samples(const Scenario& s);

/// Reads and validates a scenario. Throws ConfigError with "FILE:LINE: KEY: expected ..." on bad input.
Scenario load_scenario(const std::string& path, const ScenarioOverrides& overrides);

/// Builds a scenario from YAML text (tests, programmatic use); `name` stands in for the file in messages.
Scenario parse_scenario(YAML::Node root, std::shared_ptr<ConfigSource> source, const ScenarioOverrides& overrides);

/// The plant of a scenario; throws ConfigError naming the plant keys when the model cannot be loaded.
plant::CartPoleModel load_plant(const Scenario& scenario);

/// The saturation |u| <= this [N] that runs and designs use: control.u_max or the bound of plant.actuator's
/// ctrlrange/forcerange, whichever is smaller (inf when neither limits u).
double effective_u_max_N(const Scenario& scenario, const plant::CartPoleModel& model);

}  // namespace ipbench::sim
