#pragma once
// The controller interface of the built-in controllers, configure, reset, compute; plugins are adapted to it from the
// plain-C plugin ABI (api/ipbench_plugin.h) by app/plugins.cpp.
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
#include "control/linear_model.hpp"

namespace ipbench {

/// What the runner hands a controller at configuration time.
struct ControllerContext {
  control::StateSpace plant;              ///< continuous linear design model: A 4x4, B 4x1 (force on cart), C = I4
  std::string design_model;               ///< "analytic" or "mujoco": where `plant` came from
  std::vector<std::string> output_names;  ///< measured outputs, in the order of StepInput::y
  Eigen::MatrixXd output_matrix;          ///< q x 4: y = output_matrix * state (+ noise)
  std::vector<double> noise_std;          ///< per measured output, absolute std of the sensor noise
  double control_period_s = 0.01;         ///< compute() is called every control period, u held in between
  double u_max_N = std::numeric_limits<double>::infinity();  ///< actuator saturation (inf = none)
  std::string preset;                     ///< plant preset ("paper", "ctms") or "" for a custom model
  /// How far ahead the runner shows the cart reference (scenario `control.reference_preview_s`, 0 = not at all):
  /// StepInput::x_ref_preview_m then holds x_ref_preview_samples values, one per control period from t.
  double reference_preview_s = 0.0;
  int x_ref_preview_samples = 0;
};

/// One call of compute(): measured outputs and the reference, plus the true state for controllers
/// explicitly configured as ideal full-state (never used by default).
struct StepInput {
  double t_s = 0.0;
  const double* y = nullptr;           ///< measured outputs (noisy), ControllerContext::output_names order
  int num_outputs = 0;
  double x_ref_m = 0.0;                ///< cart position reference
  const double* true_state = nullptr;  ///< x, x_dot, theta, theta_dot of the plant (for ideal full-state mode)
  /// r(t + k T) [m] for k = 0 .. ControllerContext::x_ref_preview_samples - 1, T the control period; null without
  /// preview. (Plugins see these fields as the C struct ipbench_step_input, api/ipbench_plugin.h.)
  const double* x_ref_preview_m = nullptr;
};

/// Hot-loop status: never throw from compute().
enum class StepStatus : int { ok = 0, failed = 1 };

/// Everything `ipbench design` prints about a configured controller.
struct DesignReport {
  std::vector<std::pair<std::string, Eigen::MatrixXd>> gains;  ///< named gain matrices and design weights
  std::vector<std::pair<std::string, double>> scalars;         ///< named scalar results (gamma, rcond, ...)
  /// The controller as a continuous LTI system from its input (the measured outputs, or the true state when
  /// reads_true_state) to u. Absent for nonlinear controllers.
  std::optional<control::StateSpace> state_space;
  bool reads_true_state = false;
  std::vector<std::string> warnings;
  /// Structured, controller-specific report (e.g. `parameters`, a rank report), as YAML so the API stays free of
  /// JSON; each top-level key becomes a key of `ipbench design --json`. Null when a controller has none.
  YAML::Node details;
};

/// Named counters of the run since the last reset() (e.g. QP iterations), written into metrics.json.
using RunStatistics = std::vector<std::pair<std::string, double>>;

/// The force the actuator applies for a requested u [N]: u clipped to +/- u_max_N (inf = unsaturated). The
/// runner applies it to what compute() returns; a controller that models its actuator (an estimator fed with
/// the applied force, anti-windup) calls the same function, so saturation is defined in this one place.
inline double saturate_force_N(double u_N, double u_max_N) { return u_N < -u_max_N ? -u_max_N : (u_N > u_max_N ? u_max_N : u_N); }

/// A cart-pole controller. configure() may throw ConfigError (bad YAML) or control::DesignError;
/// reset() and compute() should not throw (a throw from compute() fails that run) and compute() must not allocate.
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
};

}  // namespace ipbench
