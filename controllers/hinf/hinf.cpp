#include "controllers/hinf/hinf.hpp"

#include <cmath>
#include <string>

#include "control/lti.hpp"

namespace ipbench::controllers {

control::GeneralizedPlant HinfController::generalized_plant(const control::StateSpace& plant, const Eigen::MatrixXd& C,
                                                            const Eigen::Matrix4d& Q, double R, double W,
                                                            const Eigen::MatrixXd& V) {
  const Eigen::Index q = C.rows();
  control::GeneralizedPlant P;
  P.A = plant.A;
  // w = [d; n]: d the force disturbance (enters like u), n the sensor noise, one per measured output.
  P.B1 = Eigen::MatrixXd::Zero(4, 1 + q);
  P.B1.col(0) = std::sqrt(W) * plant.B;
  P.B2 = plant.B;
  // z = [Q^1/2 x; R^1/2 u].
  P.C1 = Eigen::MatrixXd::Zero(5, 4);
  P.C1.topRows(4) = control::psd_sqrt(Q);
  P.D11 = Eigen::MatrixXd::Zero(5, 1 + q);
  P.D12 = Eigen::MatrixXd::Zero(5, 1);
  P.D12(4, 0) = std::sqrt(R);
  P.C2 = C;
  P.D21 = Eigen::MatrixXd::Zero(q, 1 + q);
  P.D21.rightCols(q) = V.diagonal().cwiseSqrt().asDiagonal();
  P.D22 = Eigen::MatrixXd::Zero(q, 1);
  return P;
}

void HinfController::configure(ConfigBlock& block, const ControllerContext& context) {
  require_cartpole_states(block, context);
  plant_ = context.plant;
  C_ = context.output_matrix;
  num_outputs_ = static_cast<int>(C_.rows());
  Q_ = block.get_matrix("Q", 4, 4);
  if (!control::is_symmetric_psd(Q_)) block.fail("Q", "a symmetric positive semi-definite 4x4 matrix");
  R_ = block.get_double("R", Range::positive());
  W_ = block.get_double("disturbance_intensity", Range::positive());
  if (block.raw("noise_intensity").IsSequence()) {
    V_ = block.get_matrix("noise_intensity", num_outputs_, 1).col(0).asDiagonal();
    if (V_.diagonal().minCoeff() <= 0.0) block.fail("noise_intensity", "positive intensities, one per measured output");
  } else {
    V_ = Eigen::MatrixXd::Identity(num_outputs_, num_outputs_) * block.get_double("noise_intensity", Range::positive());
  }
  margin_ = block.get_double("gamma_margin", Range::non_negative());
  rel_tol_ = block.get_double("gamma_rel_tol", Range{0.0, 0.5, true});
  block.finish();

  design_ = control::hinf_gamma_iteration(generalized_plant(plant_, C_, Q_, R_, W_, V_), margin_, rel_tol_);
  const control::StateSpace& K = design_.controller.K;
  const control::DiscreteSystem d = control::zoh_discretize(K.A, K.B, context.control_period_s);
  Ad_ = d.Ad;
  Bd_ = d.Bd;
  Ck_ = K.C.row(0);
  Dk_ = K.D.row(0);

  warnings_.clear();
  sampled_radius_ = control::spectral_radius(
      control::sampled_closed_loop_matrix(control::measured_plant(plant_, C_), K, context.control_period_s));
  if (!(sampled_radius_ < 1.0))
    warnings_.push_back("the loop sampled at " + std::to_string(context.control_period_s) +
                        " s is unstable (spectral radius " + std::to_string(sampled_radius_) +
                        "): raise gamma_margin or lower the control period");
  reset();
}

void HinfController::reset() {
  xk_.setZero();
  xk_next_.setZero();
}

StepStatus HinfController::compute(const StepInput& input, double& u_N) {
  if (input.num_outputs != num_outputs_) return StepStatus::failed;
  const Eigen::Map<const MeasVector> y(input.y, num_outputs_);
  // Reference: the controller regulates y to 0, so shift the measured cart position by x_ref.
  MeasVector e = y;
  for (int i = 0; i < num_outputs_; ++i)
    if (C_(i, 0) != 0.0) e(i) -= C_(i, 0) * input.x_ref_m;
  const double u = Ck_.dot(xk_) + Dk_.dot(e);
  if (!std::isfinite(u)) return StepStatus::failed;
  u_N = u;
  xk_next_.noalias() = Ad_ * xk_;
  xk_next_.noalias() += Bd_ * e;
  xk_ = xk_next_;
  return StepStatus::ok;
}

DesignReport HinfController::design_report() const {
  DesignReport r;
  const control::StateSpace& K = design_.controller.K;
  r.gains.emplace_back("AK", K.A);
  r.gains.emplace_back("BK", K.B);
  r.gains.emplace_back("CK", K.C);
  r.gains.emplace_back("DK", K.D);
  r.gains.emplace_back("Q", Eigen::MatrixXd(Q_));
  r.gains.emplace_back("R", Eigen::MatrixXd::Constant(1, 1, R_));
  r.gains.emplace_back("disturbance_intensity", Eigen::MatrixXd::Constant(1, 1, W_));
  r.gains.emplace_back("noise_intensity", V_);
  r.gains.emplace_back("rcond", Eigen::MatrixXd(design_.controller.rcond));
  r.scalars.emplace_back("gamma", design_.controller.gamma);
  r.scalars.emplace_back("gamma_opt", design_.gamma_opt);
  r.scalars.emplace_back("gamma_infeasible", design_.gamma_infeasible);
  r.scalars.emplace_back("gamma_achieved", design_.achieved_norm);
  r.scalars.emplace_back("gamma_iterations", design_.iterations);
  r.scalars.emplace_back("sampled_loop_spectral_radius", sampled_radius_);
  r.state_space = K;
  r.warnings = warnings_;
  return r;
}

}  // namespace ipbench::controllers
