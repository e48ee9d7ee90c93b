#include "controllers/common/kalman_estimator.hpp"

#include <string>

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::controllers {

void KalmanEstimator::read_settings(ConfigBlock& block, int num_outputs) {
  num_outputs_ = num_outputs;
  process_noise_ = block.get_double("process_noise", Range::positive());
  if (block.raw("measurement_noise").IsSequence()) {
    measurement_noise_ = block.get_matrix("measurement_noise", num_outputs_, 1).col(0).asDiagonal();
    if (measurement_noise_.diagonal().minCoeff() <= 0.0) block.fail("measurement_noise", "positive intensities");
  } else {
    measurement_noise_ = Eigen::MatrixXd::Identity(num_outputs_, num_outputs_) *
                         block.get_double("measurement_noise", Range::positive());
  }
}

void KalmanEstimator::design(const ControllerContext& context) {
  plant_ = context.plant;
  C_ = context.output_matrix;
  if (C_.rows() != num_outputs_)
    throw control::DesignError("KalmanEstimator: settings read for " + std::to_string(num_outputs_) +
                               " outputs, but the context measures " + std::to_string(C_.rows()));
  const control::KalmanDesign kf = control::design_kalman(
      plant_.A, plant_.B, C_, Eigen::MatrixXd::Constant(1, 1, process_noise_), measurement_noise_);
  L_ = kf.L;
  poles_ = kf.fare.closed_loop_poles;
  Eigen::MatrixXd inputs(4, 1 + num_outputs_);
  inputs << plant_.B, L_;
  const control::DiscreteSystem d = control::zoh_discretize(plant_.A - L_ * C_, inputs, context.control_period_s);
  Phi_ = d.Ad;
  Gamma_u_ = d.Bd.col(0);
  Gamma_y_ = d.Bd.rightCols(num_outputs_);
  reset();
}

void KalmanEstimator::update(const double* y, double u_applied_N) {
  const Eigen::Map<const MeasVector> ym(y, num_outputs_);
  x_next_.noalias() = Phi_ * x_hat_;
  x_next_.noalias() += Gamma_y_ * ym;
  x_next_ += Gamma_u_ * u_applied_N;
  x_hat_ = x_next_;
}

control::StateSpace KalmanEstimator::state_space() const {
  control::StateSpace s;
  s.A = plant_.A - L_ * C_;
  s.B.resize(4, 1 + num_outputs_);
  s.B << plant_.B, L_;
  s.C = Eigen::MatrixXd::Identity(4, 4);
  s.D = Eigen::MatrixXd::Zero(4, 1 + num_outputs_);
  return s;
}

control::StateSpace KalmanEstimator::feedback_controller(const Eigen::RowVector4d& K) const {
  control::StateSpace s;
  s.A = plant_.A - plant_.B * K - L_ * C_;
  s.B = L_;
  s.C = -K;
  s.D = Eigen::MatrixXd::Zero(1, num_outputs_);
  return s;
}

control::StateSpace KalmanEstimator::measured_plant() const {
  control::StateSpace s = plant_;
  s.C = C_;
  s.D = Eigen::MatrixXd::Zero(num_outputs_, 1);
  return s;
}

Eigen::Matrix4d KalmanEstimator::noise_covariance(const std::vector<double>& noise_std) const {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(num_outputs_, num_outputs_);
  for (int i = 0; i < num_outputs_ && i < static_cast<int>(noise_std.size()); ++i) N(i, i) = noise_std[i] * noise_std[i];
  const Eigen::Matrix4d W = Gamma_y_ * N * Gamma_y_.transpose();
  // Discrete Lyapunov equation by doubling: P = sum_k Phi^k W Phi^kT (Phi is stable: eig(A - L C) < 0).
  Eigen::Matrix4d P = W, F = Phi_;
  for (int i = 0; i < 60; ++i) {
    const Eigen::Matrix4d next = P + F * P * F.transpose();
    F = F * F;
    const bool done = (next - P).norm() <= 1e-15 * next.norm();
    P = next;
    if (done) break;
  }
  return 0.5 * (P + P.transpose());
}

void KalmanEstimator::report(DesignReport& r) const {
  r.gains.emplace_back("L", L_);
  r.gains.emplace_back("process_noise", Eigen::MatrixXd::Constant(1, 1, process_noise_));
  r.gains.emplace_back("measurement_noise", measurement_noise_);
}

}  // namespace ipbench::controllers
