#pragma once
// Steady-state Kalman filter on the measured outputs, run exactly discretized at the control period: the
// estimator that controllers/lqr uses, shared by the controllers that need velocities (smc, blqg).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "api/controller.hpp"

namespace ipbench::controllers {

/// x_hat' = A x_hat + B u + L (y - C x_hat), L from control::design_kalman for x' = A x + B (u + w), y = C x + v,
/// E[w w^T] = process_noise, E[v v^T] = measurement_noise; run as x_hat[k+1] = Phi x_hat[k] + Gu u[k] + Gy y[k]
/// (zero-order hold of u and y over the control period). x_hat[k] is the one-step prediction from y[0..k-1].
class KalmanEstimator {
 public:
  /// Reads `process_noise` (a positive number) and `measurement_noise` (a positive number or one per output)
  /// from block, then designs and discretizes the filter. Throws ConfigError on bad keys, DesignError if the
  /// filter Riccati equation has no stabilizing solution.
  void configure(ConfigBlock& block, const ControllerContext& context) {
    read_settings(block, static_cast<int>(context.output_matrix.rows()));
    design(context);
  }
  /// The key-reading half of configure(), for a controller that may not run the filter (lqr's ideal_full_state).
  void read_settings(ConfigBlock& block, int num_outputs);
  /// The design half of configure(): the filter for the settings read. Throws DesignError as configure() does.
  void design(const ControllerContext& context);
  void reset() { x_hat_.setZero(); }
  const Eigen::Vector4d& estimate() const { return x_hat_; }
  /// Advances the estimate with this period's measurement y (num_outputs() values) and applied force; no allocation.
  void update(const double* y, double u_applied_N);
  int num_outputs() const { return num_outputs_; }
  /// One observer-based control step: u = law(x_hat - [x_ref; 0; 0; 0]), then the estimate advances with the
  /// force the actuator applies (u clipped to +/- u_max_N). Fails on a wrong measurement count or a non-finite u.
  template <typename Law>
  StepStatus control_step(const StepInput& input, double u_max_N, const Law& law, double& u_N) {
    if (input.num_outputs != num_outputs_ || !input.y) return StepStatus::failed;
    Eigen::Vector4d e = x_hat_;
    e(0) -= input.x_ref_m;
    const double u = law(e);
    if (!std::isfinite(u)) return StepStatus::failed;
    u_N = u;
    update(input.y, std::clamp(u, -u_max_N, u_max_N));
    return StepStatus::ok;
  }

  const Eigen::MatrixXd& L() const { return L_; }                   ///< continuous gain, 4 x q
  const Eigen::VectorXcd& poles() const { return poles_; }          ///< eig(A - L C)
  double process_noise() const { return process_noise_; }
  const Eigen::MatrixXd& measurement_noise() const { return measurement_noise_; }
  /// The estimator as an LTI system from [u; y] to x_hat: (A - L C, [B, L], I, 0).
  control::StateSpace state_space() const;
  /// The observer-based controller u = -K x_hat as an LTI system from y to u: (A - B K - L C, L, -K, 0).
  control::StateSpace feedback_controller(const Eigen::RowVector4d& K) const;
  /// The design plant with the measured outputs, (A, B, C, 0): the other half of a sampled-loop check.
  control::StateSpace measured_plant() const;
  /// Steady-state covariance of the estimation error the sensor noise alone causes (white, per-sample std
  /// `noise_std` per output): P = Phi P Phi^T + Gy diag(noise_std^2) Gy^T.
  Eigen::Matrix4d noise_covariance(const std::vector<double>& noise_std) const;
  /// Gains and weights for a DesignReport, named L, process_noise, measurement_noise.
  void report(DesignReport& r) const;

 private:
  using MeasVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  using GainY = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 4>;
  control::StateSpace plant_;
  Eigen::MatrixXd C_;
  int num_outputs_ = 0;
  double process_noise_ = 0.0;
  Eigen::MatrixXd measurement_noise_;
  Eigen::MatrixXd L_;
  Eigen::VectorXcd poles_;
  Eigen::Matrix4d Phi_ = Eigen::Matrix4d::Identity();
  Eigen::Vector4d Gamma_u_ = Eigen::Vector4d::Zero();
  GainY Gamma_y_;
  Eigen::Vector4d x_hat_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d x_next_ = Eigen::Vector4d::Zero();
};

}  // namespace ipbench::controllers
