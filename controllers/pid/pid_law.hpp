#pragma once
// The PID cascade as a linear system: the single definition of the control law that the controller runs
// (exactly discretized), that `ipbench design` reports and that the tuner optimizes. Eigen only.
#include <Eigen/Dense>

#include "control/linear_model.hpp"

namespace ipbench::controllers {

/// Gains of the PID cascade. Sign convention of the plant (theta > 0 where a positive force tips the pole):
///   inner loop  u = kp e + ki int(e) dt - kd d/dt(theta)_f,   e = theta_ref - theta
///   outer loop  theta_ref = kp_x (x - x_ref) + kd_x d/dt(x)_f   (cascade only; theta_ref = 0 otherwise)
/// where (.)_f is the first-order filtered derivative s / (tf s + 1). All gains are >= 0 for a stabilizing
/// design: the outer loop has positive gains because the pole must first lean toward the cart's target
/// (theta > 0 tips the pole top toward -x) for the cart to be brought back.
struct PidGains {
  double kp = 0.0;       ///< [N/rad]
  double ki = 0.0;       ///< [N/(rad s)]
  double kd = 0.0;       ///< [N s/rad]
  double tf_s = 0.02;    ///< derivative filter time constant of the theta loop [s]
  bool cascade = true;   ///< outer cart-position loop on
  double kp_x = 0.0;     ///< [rad/m]
  double kd_x = 0.0;     ///< [rad s/m]
  double tf_x_s = 0.02;  ///< derivative filter time constant of the cart loop [s]
};

/// Which states the controller has (in this order, only those present): the integral action v (when ki > 0),
/// the theta filter state (when kd > 0), the x filter state (when cascade and kd_x > 0).
struct PidStates {
  int integral = -1, theta_filter = -1, x_filter = -1;
  int count = 0;
};
PidStates pid_states(const PidGains& g);

/// The controller as a continuous LTI system from w = [x - x_ref, theta] to u with anti-windup inactive:
/// A (n x n), B (n x 2), C (1 x n), D (1 x 2), n = pid_states(g).count (0 to 3).
control::StateSpace pid_state_space(const PidGains& g);

/// The equivalent state-feedback gain u = -K [x, x_dot, theta, theta_dot] of the cascade without integral
/// and with ideal derivatives: K = [-kp kp_x, -kp kd_x, kp, kd].
Eigen::RowVector4d pid_equivalent_state_feedback(const PidGains& g);

/// First-order filtered derivative s / (tf s + 1), exactly discretized with its input held over the period
/// (the same recurrence as the pid's filter states): d_k = (y_k - z_k) / tf, z_{k+1} = a z_k + (1 - a) y_k,
/// a = exp(-T / tf). The state starts at the first sample (no kick at start-up).
struct FilteredDerivative {
  double a = 0.0, tf_s = 1.0, z = 0.0;
  bool started = false;
  void configure(double tf, double period_s);
  void reset() {
    z = 0.0;
    started = false;
  }
  double step(double y) {
    if (!started) {
      z = y;
      started = true;
    }
    const double d = (y - z) / tf_s;
    z = a * z + (1.0 - a) * y;
    return d;
  }
};

/// Inverse of pid_equivalent_state_feedback (ki = 0, filters kept from `filters`); K(2) must be > 0.
PidGains pid_from_state_feedback(const Eigen::RowVector4d& K, const PidGains& filters);

}  // namespace ipbench::controllers
