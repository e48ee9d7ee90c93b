#pragma once
// The plain types a controller sees, shared by ipbench's own interface (api/controller.hpp, api/config.hpp) and the
// plugin SDK (api/plugin.hpp): one definition of each, so the two interfaces cannot drift apart. Only PODs and
// trivial inline functions live here, nothing with a vtable or an allocation, and the header includes nothing but
// the standard library: what a plugin and ipbench share are these definitions, never objects (across the boundary
// only the C structs of api/ipbench_plugin.h travel).
#include <limits>

namespace ipbench {

/// Inclusive numeric range of a config read: [min, max], min excluded when min_exclusive. NaN never passes;
/// +-infinity (YAML .inf) only where the range reaches it and allow_infinite is set (keys where .inf has a
/// documented meaning, such as "no limit"), which is opt-in: allowing_infinity().
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  /// +-infinity (YAML .inf) only where the range reaches it and this is set: opt-in (allowing_infinity()), for keys
  /// where .inf has a documented meaning. NaN is never accepted.
  bool allow_infinite = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false}; }
  /// Any finite number.
  static Range any_finite() { return Range{}.finite(); }
  /// This range without its infinite ends: .inf and -.inf are rejected (the default).
  Range finite() const {
    Range r = *this;
    r.allow_infinite = false;
    return r;
  }
  /// This range with the infinite ends it reaches: opt-in, for keys where .inf has a documented meaning
  /// (u_max_N: .inf is an unsaturated actuator).
  Range allowing_infinity() const {
    Range r = *this;
    r.allow_infinite = true;
    return r;
  }
};

/// What a controller type declares up front, before any instance is configured (docs/plugins.md "Capabilities").
struct ControllerCapabilities {
  /// The type may read StepInput::true_state (ideal full-state feedback). Only such controllers are handed the
  /// true state, and only when their configuration says so (Controller::reads_true_state()); every other
  /// controller gets a null true_state (a plugin in an isolated worker: a guard page whose read fails the run
  /// with a message naming the true state).
  bool reads_true_state = false;
};

/// The time base of a design report's state_space: continuous (x' = A x + B y), or discrete with a period
/// (x[k+1] = A x[k] + B y[k], y sampled and u held every period_s).
struct TimeBase {
  bool discrete = false;
  double period_s = 0.0;  ///< the sampling period of a discrete state_space [s]; 0 for a continuous one
  static TimeBase continuous() { return {}; }
  static TimeBase sampled(double period_s) { return {true, period_s}; }
};

/// One call of compute(): measured outputs and the reference, plus the true state for controllers that declared
/// it (ControllerCapabilities::reads_true_state) and whose configuration reads it (null for every other one).
/// Plugins see these fields as the C struct ipbench_step_input (api/ipbench_plugin.h).
struct StepInput {
  double t_s = 0.0;
  const double* y = nullptr;           ///< measured outputs (noisy), ControllerContext::output_names order
  int num_outputs = 0;
  double x_ref_m = 0.0;                ///< cart position reference
  const double* true_state = nullptr;  ///< the plant's state (ControllerContext::state_names order), if declared
  /// r(t + k T) [m] for k = 0 .. ControllerContext::x_ref_preview_samples - 1, T the control period; null without
  /// preview.
  const double* x_ref_preview_m = nullptr;
};

/// Hot-loop status: never throw from compute().
enum class StepStatus : int { ok = 0, failed = 1 };

/// The force the actuator applies for a requested u [N]: u clipped to +/- u_max_N (inf = unsaturated). The
/// runner applies it to what compute() returns; a controller that models its actuator (an estimator fed with
/// the applied force, anti-windup) calls the same function, so saturation is defined in this one place.
inline double saturate_force_N(double u_N, double u_max_N) { return u_N < -u_max_N ? -u_max_N : (u_N > u_max_N ? u_max_N : u_N); }

}  // namespace ipbench
