#include "control/kalman_filter.hpp"

#include <stdexcept>
#include <string>

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::control {

void KalmanFilter::design(const StateSpace& plant, const Eigen::MatrixXd& C, double process_noise,
                          const Eigen::MatrixXd& measurement_noise, double period_s) {
  const Eigen::Index q = C.rows();
  if (plant.A.rows() != kStateSize || plant.A.cols() != kStateSize || plant.B.rows() != kStateSize ||
      plant.B.cols() != 1 || C.cols() != kStateSize || q < 1 || q > kMaxOutputs)
    throw std::invalid_argument("KalmanFilter: need A 4x4, B 4x1 and C q x 4 with 1 <= q <= 4, got A " +
                                std::to_string(plant.A.rows()) + "x" + std::to_string(plant.A.cols()) + ", B " +
                                std::to_string(plant.B.rows()) + "x" + std::to_string(plant.B.cols()) + ", C " +
                                std::to_string(q) + "x" + std::to_string(C.cols()));
  plant_ = plant;
  C_ = C;
  const KalmanDesign kf =
      design_kalman(plant_.A, plant_.B, C_, Eigen::MatrixXd::Constant(1, 1, process_noise), measurement_noise);
  L_ = kf.L;
  P_ = kf.fare.X;
  poles_ = kf.fare.closed_loop_poles;
  // u and L y enter the same continuous observer; one block exponential discretizes both under the hold.
  Eigen::MatrixXd inputs(kStateSize, 1 + q);
  inputs << plant_.B, L_;
  const DiscreteSystem d = zoh_discretize(plant_.A - L_ * C_, inputs, period_s);
  Phi_ = d.Ad;
  Gamma_u_ = d.Bd.col(0);
  Gamma_y_ = d.Bd.rightCols(q);
  reset();
}

void KalmanFilter::update(const double* y, double u_applied_N) {
  const Eigen::Map<const MeasVector> ym(y, C_.rows());
  // This order (Phi x, + Gamma_y y, + Gamma_u u) is the one the recorded results were produced with.
  x_next_.noalias() = Phi_ * x_hat_;
  x_next_.noalias() += Gamma_y_ * ym;
  x_next_ += Gamma_u_ * u_applied_N;
  x_hat_ = x_next_;
}

StateSpace KalmanFilter::state_space() const {
  const Eigen::Index q = C_.rows();
  StateSpace s;
  s.A = plant_.A - L_ * C_;
  s.B.resize(kStateSize, 1 + q);
  s.B << plant_.B, L_;
  s.C = Eigen::MatrixXd::Identity(kStateSize, kStateSize);
  s.D = Eigen::MatrixXd::Zero(kStateSize, 1 + q);
  return s;
}

StateSpace KalmanFilter::feedback_controller(const Eigen::RowVector4d& K) const {
  StateSpace s;
  s.A = plant_.A - plant_.B * K - L_ * C_;
  s.B = L_;
  s.C = -K;
  s.D = Eigen::MatrixXd::Zero(1, C_.rows());
  return s;
}

StateSpace KalmanFilter::measured_plant() const { return control::measured_plant(plant_, C_); }

Eigen::Matrix4d KalmanFilter::noise_covariance(const std::vector<double>& noise_std) const {
  const int q = num_outputs();
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(q, q);
  for (int i = 0; i < q && i < static_cast<int>(noise_std.size()); ++i) N(i, i) = noise_std[i] * noise_std[i];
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

}  // namespace ipbench::control
