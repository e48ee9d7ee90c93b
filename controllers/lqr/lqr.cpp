#include "controllers/lqr/lqr.hpp"

#include <cmath>

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::controllers {

void LqrController::configure(ConfigBlock& block, const ControllerContext& context) {
  plant_ = context.plant;
  C_ = context.output_matrix;
  num_outputs_ = static_cast<int>(C_.rows());
  u_max_N_ = context.u_max_N;
  Q_ = block.get_matrix("Q", 4, 4);
  if (!Q_.isApprox(Q_.transpose()) ||
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(Q_).eigenvalues().minCoeff() < -1e-12 * Q_.norm())
    block.fail("Q", "a symmetric positive semi-definite 4x4 matrix");
  R_ = block.get_double("R", Range::positive());
  ideal_full_state_ = block.get_bool("ideal_full_state", false);
  ConfigBlock est = block.child("estimator");
  process_noise_ = est.get_double("process_noise", Range::positive());
  if (est.raw("measurement_noise").IsSequence()) {
    measurement_noise_ = est.get_matrix("measurement_noise", num_outputs_, 1).col(0).asDiagonal();
    if (measurement_noise_.diagonal().minCoeff() <= 0.0) est.fail("measurement_noise", "positive intensities");
  } else {
    measurement_noise_ = Eigen::MatrixXd::Identity(num_outputs_, num_outputs_) *
                         est.get_double("measurement_noise", Range::positive());
  }
  est.finish();
  block.finish();

  const control::LqrDesign lqr = control::design_lqr(plant_.A, plant_.B, Q_, Eigen::MatrixXd::Constant(1, 1, R_));
  K_ = lqr.K.row(0);
  regulator_poles_ = lqr.care.closed_loop_poles;
  warnings_.clear();
  if (!ideal_full_state_) {
    const control::KalmanDesign kf = control::design_kalman(
        plant_.A, plant_.B, C_, Eigen::MatrixXd::Constant(1, 1, process_noise_), measurement_noise_);
    L_ = kf.L;
    estimator_poles_ = kf.fare.closed_loop_poles;
    // The filter runs with u and y held over each control period, exactly as the plant sees u.
    Eigen::MatrixXd inputs(4, 1 + num_outputs_);
    inputs << plant_.B, L_;
    const control::DiscreteSystem d = control::zoh_discretize(plant_.A - L_ * C_, inputs, context.control_period_s);
    Phi_ = d.Ad;
    Gamma_u_ = d.Bd.col(0);
    Gamma_y_ = d.Bd.rightCols(num_outputs_);
  }
  reset();
}

void LqrController::reset() {
  x_hat_.setZero();
  x_next_.setZero();
}

StepStatus LqrController::compute(const StepInput& input, double& u_N) {
  Eigen::Vector4d error;
  if (ideal_full_state_) {
    if (!input.true_state) return StepStatus::failed;
    error = Eigen::Map<const Eigen::Vector4d>(input.true_state);
  } else {
    if (input.num_outputs != num_outputs_) return StepStatus::failed;
    error = x_hat_;
  }
  error(0) -= input.x_ref_m;
  double u = -K_.dot(error);
  if (!std::isfinite(u)) return StepStatus::failed;
  u_N = u;
  if (!ideal_full_state_) {
    // The estimator must see the force the actuator really applies.
    const double u_applied = std::clamp(u, -u_max_N_, u_max_N_);
    const Eigen::Map<const MeasVector> y(input.y, num_outputs_);
    x_next_.noalias() = Phi_ * x_hat_;
    x_next_.noalias() += Gamma_y_ * y;
    x_next_ += Gamma_u_ * u_applied;
    x_hat_ = x_next_;
  }
  return StepStatus::ok;
}

DesignReport LqrController::design_report() const {
  DesignReport r;
  r.gains.emplace_back("K", Eigen::MatrixXd(K_));
  r.gains.emplace_back("Q", Eigen::MatrixXd(Q_));
  r.gains.emplace_back("R", Eigen::MatrixXd::Constant(1, 1, R_));
  control::StateSpace ss;
  if (ideal_full_state_) {
    r.reads_true_state = true;
    ss.A = Eigen::MatrixXd::Zero(0, 0);
    ss.B = Eigen::MatrixXd::Zero(0, 4);
    ss.C = Eigen::MatrixXd::Zero(1, 0);
    ss.D = -Eigen::MatrixXd(K_);
  } else {
    r.gains.emplace_back("L", L_);
    r.gains.emplace_back("process_noise", Eigen::MatrixXd::Constant(1, 1, process_noise_));
    r.gains.emplace_back("measurement_noise", measurement_noise_);
    ss.A = plant_.A - plant_.B * K_ - L_ * C_;
    ss.B = L_;
    ss.C = -Eigen::MatrixXd(K_);
    ss.D = Eigen::MatrixXd::Zero(1, num_outputs_);
  }
  r.state_space = ss;
  r.warnings = warnings_;
  return r;
}

}  // namespace ipbench::controllers
