#include "controllers/blqg/blqg.hpp"

#include <algorithm>
#include <cmath>

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::controllers {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

void BlqgController::configure(ConfigBlock& block, const ControllerContext& context) {
  require_cartpole_states(block, context);
  plant_ = context.plant;
  C_ = context.output_matrix;
  u_max_N_ = context.u_max_N;
  ConfigBlock outer = block.child("outer_lqr");
  Qo_ = outer.get_matrix("Q", 2, 2);
  if (!control::is_symmetric_psd(Qo_) || Qo_(0, 0) <= 0.0)
    outer.fail("Q", "a symmetric positive semi-definite 2x2 matrix over (zeta, eta) with a positive weight on zeta");
  Ro_ = outer.get_double("R", Range::positive());
  outer.finish();
  ConfigBlock bs = block.child("backstepping");
  theta_budget_ = bs.get_double("theta_per_newton_rad", Range::positive());
  disturbance_bound_ = bs.get_double("disturbance_bound_N", Range::positive());
  const double c_min = bs.get_double("min_gain_per_s", Range::positive());
  const std::string last = bs.get_string("last_step", std::vector<std::string>{"nonlinear", "linear"});
  nonlinear_ = last == "nonlinear";
  bs.finish();
  ConfigBlock est = block.child("estimator");
  estimator_.configure(est, context);
  est.finish();
  block.finish();

  const Eigen::MatrixXd& A = plant_.A;
  const Eigen::MatrixXd& B = plant_.B;
  b4_ = B(3, 0);
  if (!(std::abs(b4_) > 0.0)) throw control::DesignError("blqg: the force does not reach theta_dot (B(3) = 0)");
  lambda_ = B(1, 0) / b4_;
  T_.setIdentity();
  T_(0, 2) = -lambda_;
  T_(1, 3) = -lambda_;
  Axi_ = T_ * A * T_.inverse();
  const Eigen::Vector4d Bxi = T_ * B;
  warnings_.clear();
  // The chain is exact on the analytic model; a numerical (MuJoCo) model leaves small couplings that the design
  // neglects (the closed-loop poles in `design` show their effect).
  const double scale = A.cwiseAbs().maxCoeff();
  const double neglected = std::max({Axi_.block(0, 3, 2, 1).cwiseAbs().maxCoeff(), std::abs(Axi_(2, 0)),
                                     std::abs(Axi_(2, 1)), std::abs(Axi_(2, 2)), std::abs(Axi_(2, 3) - 1.0)});
  if (neglected > 1e-6 * scale)
    warnings_.push_back("the design model is not exactly in strict-feedback form: couplings up to " + num(neglected) +
                        " neglected");

  // 1. Outer LQR: (zeta, eta) with theta as input.
  const Eigen::Matrix2d Ao = Axi_.topLeftCorner(2, 2);
  const Eigen::Vector2d Bo = Axi_.block(0, 2, 2, 1);
  const control::LqrDesign outer_lqr = control::design_lqr(Ao, Bo, Qo_, Eigen::MatrixXd::Constant(1, 1, Ro_));
  Po_ = outer_lqr.care.X;
  Ko_ = outer_lqr.K.row(0);

  // 2.-3. Backstepping gains: with the outer loop frozen, a constant force d gives the inner loop
  // (z3' = -c3 z3 + z4, z4' = -z3 - c4 z4 + b4 d) a static angle b4 d / (1 + c3 c4); c3 = c4 = c meets the budget.
  const double c2 = std::abs(b4_) * disturbance_bound_ / theta_budget_ - 1.0;
  c3_ = c4_ = std::max(c_min, std::sqrt(std::max(0.0, c2)));

  Eigen::RowVector4d r_td = Eigen::RowVector4d::Zero();
  r_td.head<2>() = -Ko_;
  Eigen::RowVector4d e3 = Eigen::RowVector4d::Zero(), e4 = Eigen::RowVector4d::Zero();
  e3(2) = 1.0;
  e4(3) = 1.0;
  r_z3_ = e3 - r_td;
  // V = V1 + Ro (z3^2 + z4^2): weighting z3 like the outer loop weights its input makes the cross term of step 2,
  // (2 / (2 Ro)) Bo^T Po xi_o = Ko xi_o, dimensionally an angle rate.
  Eigen::RowVector4d cross = Eigen::RowVector4d::Zero();
  cross.head<2>() = Bo.transpose() * Po_ / Ro_;
  const Eigen::RowVector4d r_alpha = r_td * Axi_ - c3_ * r_z3_ - cross;
  r_z4_ = e4 - r_alpha;
  r_alpha_dot_ = r_alpha * Axi_;
  beta_ = r_alpha.dot(Bxi.transpose());             // u in alpha' (0 on the analytic model)
  const double denom = r_z4_.dot(Bxi.transpose());  // b4 - beta
  if (!(std::abs(denom) > 1e-12 * std::abs(b4_)))
    throw control::DesignError("blqg: the last backstepping step cannot reach u (r_z4 B = " + num(denom) + ")");
  const Eigen::RowVector4d K_xi = (r_z4_ * Axi_ + r_z3_ + c4_ * r_z4_) / denom;
  K_ = K_xi * T_;

  // Identify the rigid-body constants from the linear model (paper eqs. 3-7): a43 / b4 = g (M + m),
  // a23 / b4 = m l g, 1 / b4 = (M + m) lambda - m l, a42 = -b b4.
  const double G1 = A(3, 2) / b4_, G2 = A(1, 2) / b4_;
  gravity_ = b4_ * (G1 * lambda_ - G2);
  mass_ = G1 / gravity_;
  ml_ = G2 / gravity_;
  damping_ = -A(3, 1) / b4_;
  if (nonlinear_) {
    if (!(gravity_ > 0.0 && mass_ > 0.0 && ml_ > 0.0 && lambda_ > 0.0 && damping_ >= -1e-9) || !std::isfinite(mass_))
      throw control::DesignError("blqg: the design model does not identify a cart-pole (g = " + num(gravity_) +
                                 ", M + m = " + num(mass_) + ", m l = " + num(ml_) + ", lambda = " + num(lambda_) +
                                 ", b = " + num(damping_) + "); use backstepping.last_step: linear");
  }

  sampled_radius_ = control::spectral_radius(control::sampled_closed_loop_matrix(
      estimator_.measured_plant(), estimator_.feedback_controller(K_), context.control_period_s));
  if (!(sampled_radius_ < 1.0))
    warnings_.push_back("the linearized loop sampled at the control period is unstable (spectral radius " +
                        num(sampled_radius_) + ")");
  reset();
}

void BlqgController::reset() { estimator_.reset(); }

Eigen::Matrix4d BlqgController::lyapunov_matrix() const {
  Eigen::Matrix4d W = Eigen::Matrix4d::Zero();
  W.topLeftCorner(2, 2) = Po_;
  W += Ro_ * (r_z3_.transpose() * r_z3_ + r_z4_.transpose() * r_z4_);
  return W;
}

double BlqgController::law(const Eigen::Vector4d& e) const {
  if (!nonlinear_) return -K_.dot(e);
  const Eigen::Vector4d xi = T_ * e;
  const double v = e(1), th = e(2), w = e(3);
  const double s = std::sin(th), c = std::cos(th);
  const double D = mass_ * lambda_ - ml_ * c * c;
  const double f = (mass_ * gravity_ * s - c * (damping_ * v + ml_ * w * w * s)) / D;
  const double g = c / D;
  // z4' = omega' - alpha' = f + g u - r_alpha_dot xi - beta u must equal -z3 - c4 z4.
  return ((r_alpha_dot_ - r_z3_ - c4_ * r_z4_).dot(xi) - f) / (g - beta_);
}

StepStatus BlqgController::compute(const StepInput& input, double& u_N) {
  return estimator_.control_step(input, u_max_N_, [this](const Eigen::Vector4d& e) { return law(e); }, u_N);
}

DesignReport BlqgController::design_report() const {
  DesignReport r;
  r.gains.emplace_back("K", Eigen::MatrixXd(K_));
  r.gains.emplace_back("T", Eigen::MatrixXd(T_));
  r.gains.emplace_back("outer_Q", Eigen::MatrixXd(Qo_));
  r.gains.emplace_back("outer_R", Eigen::MatrixXd::Constant(1, 1, Ro_));
  r.gains.emplace_back("outer_K", Eigen::MatrixXd(Ko_));
  r.gains.emplace_back("outer_P", Eigen::MatrixXd(Po_));
  estimator_.report(r);
  r.gains.emplace_back("regulator_poles", control::poles_re_im(control::sorted_eigenvalues(plant_.A - plant_.B * K_)));
  r.gains.emplace_back("estimator_poles", control::poles_re_im(estimator_.poles()));
  r.scalars.emplace_back("lambda_m", lambda_);
  r.scalars.emplace_back("c3_per_s", c3_);
  r.scalars.emplace_back("c4_per_s", c4_);
  r.scalars.emplace_back("sampled_loop_spectral_radius", sampled_radius_);
  if (!nonlinear_) {
    r.state_space = estimator_.feedback_controller(K_);
  } else {
    r.scalars.emplace_back("identified_total_mass_kg", mass_);
    r.scalars.emplace_back("identified_ml_kgm", ml_);
    r.scalars.emplace_back("identified_gravity_mps2", gravity_);
    r.scalars.emplace_back("identified_damping_Nspm", damping_);
  }
  r.warnings = warnings_;
  return r;
}

}  // namespace ipbench::controllers
