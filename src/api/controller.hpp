#pragma once
// The controller interface of the built-in controllers, configure, reset, compute; plugins are adapted to it from the
// plain-C plugin ABI (api/ipbench_plugin.h) by app/plugins.cpp. The plain types (Range, StepInput, StepStatus,
// TimeBase, ControllerCapabilities, saturate_force_N) are shared with the plugin SDK (api/controller_types.hpp);
// ControllerContext, DesignReport and Controller are mirrored there (api/plugin.hpp) field by field.
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "api/config.hpp"
#include "api/controller_types.hpp"
#include "control/linear_model.hpp"

namespace ipbench {

/// What the runner hands a controller at configuration time.
struct ControllerContext {
  control::StateSpace plant;              ///< continuous linear design model: A n x n, B n x 1 (force on cart), C = I, D = 0
  std::vector<std::string> state_names;   ///< the n states in order (x, x_dot, theta, theta_dot for the cart-pole)
  std::string design_model;               ///< "analytic" or "mujoco": where `plant` came from
  std::vector<std::string> output_names;  ///< measured outputs, in the order of StepInput::y
  Eigen::MatrixXd output_matrix;          ///< q x n: y = output_matrix * state (+ noise)
  std::vector<double> noise_std;          ///< per measured output, absolute std of the sensor noise
  double control_period_s = 0.01;         ///< compute() is called every control period, u held in between
  double u_max_N = std::numeric_limits<double>::infinity();  ///< actuator saturation (inf = none), in input_unit
  std::string input_unit = "N";  ///< unit of u (plant.input_unit): N for a force on the cart, V for a motor's voltage
  std::string preset;                     ///< plant preset ("paper", "ctms", "ip02") or "" for a custom model
  /// How far ahead the runner shows the cart reference (scenario `control.reference_preview_s`, 0 = not at all):
  /// StepInput::x_ref_preview_m then holds x_ref_preview_samples values, one per control period from t.
  double reference_preview_s = 0.0;
  int x_ref_preview_samples = 0;
  /// What sits between controller and plant (docs/plants.md "Between controller and plant"), all 0/false by
  /// default. The u computed at t_k reaches the plant after input_delay_s .. input_delay_max_s (equal: no jitter),
  /// plus control_period_s with computation_delay; y_i at t is the state of t - measurement_delay_s[i], + noise,
  /// rounded to a whole multiple of resolution[i] (0: not quantized). Whole numbers of physics steps [s].
  double input_delay_s = 0.0;
  double input_delay_max_s = 0.0;
  bool computation_delay = false;
  std::vector<double> measurement_delay_s;  ///< per measured output [s]
  std::vector<double> resolution;           ///< per measured output, in the output's unit (0 = none)
};

/// Throws ConfigError "PATH: this controller needs the 4-state cart-pole model (x, x_dot, theta, theta_dot); the
/// design model has N states" unless the context's model is that one: for controllers written for it.
void require_cartpole_states(const ConfigBlock& block, const ControllerContext& context);

/// Everything `ipbench design` prints about a configured controller.
struct DesignReport {
  std::vector<std::pair<std::string, Eigen::MatrixXd>> gains;  ///< named gain matrices and design weights
  std::vector<std::pair<std::string, double>> scalars;         ///< named scalar results (gamma, rcond, ...)
  /// The controller as an LTI system from its input (the measured outputs, or the true state when
  /// reads_true_state) to u, in time_base. Absent for nonlinear controllers.
  std::optional<control::StateSpace> state_space;
  /// state_space is continuous (the default) or discrete with a period (then the loop analysis closes it with
  /// the plant discretized by a zero-order hold at that period and judges stability by |z| < 1).
  TimeBase time_base;
  bool reads_true_state = false;
  /// The design accounts for the context's input, computation and measurement delays (a delay-augmented model, a
  /// predictor). When false and the scenario delays anything, the engine adds a warning saying so
  /// ("designed without compensating the 20 ms input delay ...", engine::watched_design_report).
  bool compensates_delays = false;
  std::vector<std::string> warnings;
  /// Structured, controller-specific report (e.g. `parameters`, a rank report), as YAML so the API stays free of
  /// JSON; each top-level key becomes a key of `ipbench design --json`. Null when a controller has none.
  YAML::Node details;
};

/// Named counters of the run since the last reset() (e.g. QP iterations), written into metrics.json.
using RunStatistics = std::vector<std::pair<std::string, double>>;

/// A cart-pole controller. configure() may throw ConfigError (bad YAML) or any other exception (design failed);
/// reset() and compute() should not throw (a throw from compute() fails that run) and compute() must not allocate.
/// A type that reads StepInput::true_state declares it in its factory (ControllerFactory::capabilities).
class Controller {
 public:
  virtual ~Controller() = default;
  /// Reads its parameters from block (user YAML over the controller's defaults) and designs itself.
  virtual void configure(ConfigBlock& block, const ControllerContext& context) = 0;
  /// Clears internal state for a new run (estimator, integrators).
  virtual void reset() = 0;
  /// Writes the force on the cart [N] for this control period into u_N, saturated or not: the runner applies
  /// saturate_force_N to it either way, so a controller returns whichever keeps it simplest.
  virtual StepStatus compute(const StepInput& input, double& u_N) = 0;
  /// Gains, LTI form and notes of the configured design.
  virtual DesignReport design_report() const = 0;
  /// Counters of the run since the last reset(); cheap (read after every run). Empty by default.
  virtual RunStatistics run_statistics() const { return {}; }
  /// Whether this configured instance reads StepInput::true_state (asked after configure(); false by default).
  /// Only a type whose factory declares capabilities.reads_true_state may say yes; the runner hands the true
  /// state to exactly these instances (every other one gets null). design_report().reads_true_state agrees.
  virtual bool reads_true_state() const { return false; }
};

/// Deletes a controller through the function of the library that created it (plugins) or with delete.
struct ControllerDeleter {
  void (*destroy)(Controller*) = nullptr;
  void operator()(Controller* c) const {
    if (destroy) destroy(c);
    else delete c;
  }
};
using ControllerPtr = std::unique_ptr<Controller, ControllerDeleter>;

/// How a controller type is made: its registered name, a factory and its default YAML block.
struct ControllerFactory {
  std::string name;
  std::string description;
  std::string default_yaml;    ///< the one place the controller's defaults live
  std::string default_source;  ///< where default_yaml came from, for messages
  std::function<ControllerPtr()> create;
  ControllerCapabilities capabilities{};  ///< declared up front: may its instances read the true state?
};

}  // namespace ipbench
