#pragma once
// The linear part of the fuzzy sliding-mode controller: sliding surface, equivalent control, reaching law and
// the state estimator, as the controller runs them and as the tuner optimizes them. Eigen + SLICOT only.
#include <Eigen/Dense>
#include <complex>

#include "control/linear_model.hpp"

namespace ipbench::controllers {

/// Sliding surface s = c x by Ackermann's formula for sliding modes (Ackermann & Utkin, IEEE TAC 43(2), 1998):
/// c = e^T p(A), e^T = [0 0 0 1] [B AB A^2B A^3B]^{-1}, p(s) = prod_i (s - lambda_i) over the three sliding-mode
/// poles. Then c B = 1 and the motion on s = 0 (with the equivalent control) has exactly the poles lambda_i.
/// Throws control::DesignError if (A, B) is not controllable.
Eigen::RowVector4d sliding_surface(const Eigen::Matrix4d& A, const Eigen::Vector4d& B, const Eigen::Vector3cd& poles);

/// The linear part u = -(c A + eta c) x (equivalent control -c A x for c B = 1, plus the linear reaching term
/// -eta s) as a state-feedback gain; the closed loop has the sliding poles and -eta.
Eigen::RowVector4d fsmc_linear_gain(const Eigen::Matrix4d& A, const Eigen::RowVector4d& c, double eta);

/// Steady-state Kalman filter x_hat' = A x_hat + B u + L (y - C x_hat) run by its exact zero-order-hold
/// discretization at the period (the same estimator as the lqr controller's):
/// x_hat[k+1] = Phi x_hat[k] + Gamma_u u[k] + Gamma_y y[k].
struct DiscreteEstimator {
  Eigen::MatrixXd L;        ///< continuous gain, 4 x q
  Eigen::Matrix4d Phi;
  Eigen::Vector4d Gamma_u;
  Eigen::MatrixXd Gamma_y;  ///< 4 x q
  Eigen::VectorXcd poles;   ///< eig(A - L C)
};
DiscreteEstimator design_discrete_estimator(const control::StateSpace& plant, const Eigen::MatrixXd& C,
                                            double process_noise, const Eigen::MatrixXd& measurement_noise,
                                            double period_s);

}  // namespace ipbench::controllers
