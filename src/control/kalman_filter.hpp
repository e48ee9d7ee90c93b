#pragma once
// Steady-state continuous Kalman filter on the cart-pole state, run by its exact zero-order-hold discretization
// at the control period. Eigen + SLICOT only: the one estimator of the controllers (lqr, smc, blqg, fsmc).
#include <Eigen/Dense>
#include <vector>

#include "control/linear_model.hpp"

namespace ipbench::control {

/// x_hat' = A x_hat + B u + L (y - C x_hat), L from design_kalman for x' = A x + B (u + w), y = C x + v,
/// E[w w^T] = process_noise, E[v v^T] = measurement_noise; run as x_hat[k+1] = Phi x_hat[k] + Gamma_u u[k] +
/// Gamma_y y[k] (zero-order hold of u and y over the period). x_hat[k] is the one-step prediction from y[0..k-1].
class KalmanFilter {
 public:
  static constexpr int kMaxOutputs = kStateSize;

  /// Designs and discretizes the filter of plant (A 4x4, B 4x1) measured through C (q x 4, 1 <= q <= 4) with
  /// process-noise intensity process_noise (> 0, on the force) and measurement_noise (q x q, positive definite) at
  /// period_s. Throws DesignError if the filter Riccati equation has no stabilizing solution, std::invalid_argument
  /// on wrong sizes. Resets the estimate to 0.
  void design(const StateSpace& plant, const Eigen::MatrixXd& C, double process_noise,
              const Eigen::MatrixXd& measurement_noise, double period_s);
  void reset() { x_hat_.setZero(); }
  const Eigen::Vector4d& estimate() const { return x_hat_; }
  /// Advances the estimate with this period's measurement y (num_outputs() values) and applied force; no allocation.
  void update(const double* y, double u_applied_N);
  int num_outputs() const { return static_cast<int>(C_.rows()); }

  const Eigen::MatrixXd& L() const { return L_; }           ///< continuous gain, 4 x q
  const Eigen::VectorXcd& poles() const { return poles_; }  ///< eig(A - L C), sorted as design_kalman returns them
  const Eigen::MatrixXd& riccati_solution() const { return P_; }  ///< P of the filter ARE
  const Eigen::Matrix4d& Phi() const { return Phi_; }
  const Eigen::Vector4d& Gamma_u() const { return Gamma_u_; }
  Eigen::MatrixXd Gamma_y() const { return Gamma_y_; }      ///< 4 x q
  /// The estimator as an LTI system from [u; y] to x_hat: (A - L C, [B, L], I, 0).
  StateSpace state_space() const;
  /// The observer-based controller u = -K x_hat as an LTI system from y to u: (A - B K - L C, L, -K, 0).
  StateSpace feedback_controller(const Eigen::RowVector4d& K) const;
  /// The design plant with the measured outputs, (A, B, C, 0): the other half of a sampled-loop check.
  StateSpace measured_plant() const;
  /// Steady-state covariance of the estimation error the sensor noise alone causes (white, per-sample std
  /// `noise_std` per output, missing entries 0): P = Phi P Phi^T + Gamma_y diag(noise_std^2) Gamma_y^T.
  Eigen::Matrix4d noise_covariance(const std::vector<double>& noise_std) const;

 private:
  using MeasVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOutputs, 1>;
  using GainY = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxOutputs>;
  StateSpace plant_;
  Eigen::MatrixXd C_;
  Eigen::MatrixXd L_, P_;
  Eigen::VectorXcd poles_;
  Eigen::Matrix4d Phi_ = Eigen::Matrix4d::Identity();
  Eigen::Vector4d Gamma_u_ = Eigen::Vector4d::Zero();
  GainY Gamma_y_;
  Eigen::Vector4d x_hat_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d x_next_ = Eigen::Vector4d::Zero();
};

}  // namespace ipbench::control
