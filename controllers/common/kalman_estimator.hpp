#pragma once
// The steady-state Kalman filter (control::KalmanFilter) as the controllers configure, run and report it: the
// estimator of lqr, shared by the controllers that need velocities (smc, blqg, fsmc).
#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "control/kalman_filter.hpp"

namespace ipbench::controllers {

/// control::KalmanFilter for x' = A x + B (u + w), y = C x + v, E[w w^T] = `process_noise`,
/// E[v v^T] = `measurement_noise`, read from a ConfigBlock; x_hat[k] is the one-step prediction from y[0..k-1].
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
  void reset() { filter_.reset(); }
  const Eigen::Vector4d& estimate() const { return filter_.estimate(); }
  /// Advances the estimate with this period's measurement y (num_outputs() values) and applied force; no allocation.
  void update(const double* y, double u_applied_N) { filter_.update(y, u_applied_N); }
  int num_outputs() const { return num_outputs_; }
  /// One observer-based control step: u = law(x_hat - [x_ref; 0; 0; 0]), then the estimate advances with the
  /// force the actuator applies (saturate_force_N(u, u_max_N)). Returns u unsaturated (the runner saturates it).
  /// Fails on a wrong measurement count or a non-finite u.
  template <typename Law>
  StepStatus control_step(const StepInput& input, double u_max_N, const Law& law, double& u_N) {
    if (input.num_outputs != num_outputs_ || !input.y) return StepStatus::failed;
    Eigen::Vector4d e = filter_.estimate();
    e(0) -= input.x_ref_m;
    const double u = law(e);
    if (!std::isfinite(u)) return StepStatus::failed;
    u_N = u;
    filter_.update(input.y, saturate_force_N(u, u_max_N));
    return StepStatus::ok;
  }

  const Eigen::MatrixXd& L() const { return filter_.L(); }           ///< continuous gain, 4 x q
  const Eigen::VectorXcd& poles() const { return filter_.poles(); }  ///< eig(A - L C)
  double process_noise() const { return process_noise_; }
  const Eigen::MatrixXd& measurement_noise() const { return measurement_noise_; }
  const control::KalmanFilter& filter() const { return filter_; }
  /// The estimator as an LTI system from [u; y] to x_hat: (A - L C, [B, L], I, 0).
  control::StateSpace state_space() const { return filter_.state_space(); }
  /// The observer-based controller u = -K x_hat as an LTI system from y to u: (A - B K - L C, L, -K, 0).
  control::StateSpace feedback_controller(const Eigen::RowVector4d& K) const { return filter_.feedback_controller(K); }
  /// The design plant with the measured outputs, (A, B, C, 0): the other half of a sampled-loop check.
  control::StateSpace measured_plant() const { return filter_.measured_plant(); }
  /// Steady-state covariance of the estimation error the sensor noise alone causes (white, per-sample std
  /// `noise_std` per output); see control::KalmanFilter::noise_covariance.
  Eigen::Matrix4d noise_covariance(const std::vector<double>& noise_std) const {
    return filter_.noise_covariance(noise_std);
  }
  /// Gains and weights for a DesignReport, named L, process_noise, measurement_noise.
  void report(DesignReport& r) const;

 private:
  int num_outputs_ = 0;
  double process_noise_ = 0.0;
  Eigen::MatrixXd measurement_noise_;
  control::KalmanFilter filter_;
};

}  // namespace ipbench::controllers
