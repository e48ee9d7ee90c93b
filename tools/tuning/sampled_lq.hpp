#pragma once
// The documented tuning cost of ipbench's baselines: the expected quadratic cost of a scenario on the
// linearized, sampled closed loop (exact zero-order hold of the plant at the control period).
//
//   J = sum_k T (x_k^T Q x_k + R u_k^2) over the scenario's duration, expected over the sensor noise,
//     = J_det (the deterministic response to the scenario's disturbance pulse and to a constant force bias)
//     + J_noise (the stationary cost rate of the measurement noise times the duration).
#include <Eigen/Dense>

#include <limits>
#include <string>
#include <vector>

#include "control/linear_model.hpp"

namespace ipbench::tuning {

/// The scenario, linearized: plant, measured outputs and their noise, disturbance and cost weights.
struct LqProblem {
  control::StateSpace plant;      ///< continuous A (4x4), B (4x1); the disturbance force enters like u
  Eigen::MatrixXd C;              ///< q x 4 measured outputs
  Eigen::VectorXd noise_std;      ///< q: std of the sensor noise per sample
  double period_s = 0.01;         ///< control period T
  double duration_s = 6.0;        ///< cost horizon (the scenario's duration)
  double pulse_start_s = 1.0, pulse_duration_s = 0.1, pulse_N = 1.0;  ///< rectangular force pulse
  double bias_N = 0.0;            ///< constant force from t = 0 (unmodelled slope or friction)
  Eigen::Matrix4d Q = Eigen::Matrix4d::Identity();
  double R = 1.0;
  /// Robustness: the loop must also be stable with the controller's output scaled by each of these factors
  /// (default: a 6 dB gain margin both ways). A violation adds margin_penalty times the excess spectral radius.
  std::vector<double> margin_gains{0.5, 2.0};
  double margin_penalty = 1e6;
};

/// A discrete controller z+ = Ad z + Bd y, u = C z + D y on the measured outputs y (x_ref = 0).
struct DiscreteController {
  Eigen::MatrixXd Ad, Bd, C, D;
};

struct LqCost {
  double total = std::numeric_limits<double>::infinity();
  double deterministic = 0.0, noise = 0.0;
  double spectral_radius = 0.0;    ///< of the sampled closed loop
  bool stable = false;
  double margin_violation = 0.0;   ///< sum over margin_gains of max(0, spectral radius - 1)
  double peak_theta_rad = 0.0;     ///< of the deterministic response
  double peak_x_m = 0.0, peak_u_N = 0.0;
  double noise_theta_std_rad = 0.0, noise_u_std_N = 0.0;  ///< stationary
};

/// Evaluates J for one controller; an unstable loop has total = inf.
LqCost evaluate_lq(const LqProblem& problem, const DiscreteController& controller);

/// Sampled closed-loop matrix over [x; z].
Eigen::MatrixXd sampled_closed_loop(const LqProblem& problem, const DiscreteController& controller);

/// The problem of a scenario file on a preset: its design model, measured outputs [x, theta] (required), noise,
/// control period, duration and first pulse; the paper's Table 3 weights Q = diag(1000, 0, 1000, 0), R = 1.
/// Throws ConfigError if the scenario has no pulse or other outputs. (Defined in scenario_problem.cpp.)
LqProblem problem_from_scenario(const std::string& scenario_path, const std::string& preset, double bias_N);

/// Stationary covariance of the closed-loop state [x; z] under the sensor noise (the loop must be stable).
Eigen::MatrixXd stationary_covariance(const LqProblem& problem, const DiscreteController& controller);

/// Solves X = A X A^T + W (A stable) by the Kronecker form.
Eigen::MatrixXd discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W);

}  // namespace ipbench::tuning
