#pragma once
// The linear part of the fuzzy sliding-mode controller, as the controller runs it and as the tuner optimizes it.
// The sliding surface is control::sliding_surface and the estimator control::KalmanFilter (via KalmanEstimator).
#include <Eigen/Dense>

namespace ipbench::controllers {

/// The linear part u = -(c A + eta c) x (equivalent control -c A x for c B = 1, plus the linear reaching term
/// -eta s) as a state-feedback gain; the closed loop has the sliding poles and -eta.
Eigen::RowVector4d fsmc_linear_gain(const Eigen::Matrix4d& A, const Eigen::RowVector4d& c, double eta);

}  // namespace ipbench::controllers
