#include "controllers/smc/smc.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::controllers {

void SmcController::configure(ConfigBlock& block, const ControllerContext& context) {
  require_cartpole_states(block, context);
  plant_ = context.plant;
  u_max_N_ = context.u_max_N;
  ConfigBlock surf = block.child("surface");
  Q_ = surf.get_matrix("Q", 4, 4);
  if (!control::is_symmetric_psd(Q_)) surf.fail("Q", "a symmetric positive semi-definite 4x4 matrix");
  R_ = surf.get_double("R", Range::positive());
  surf.finish();
  ConfigBlock reach = block.child("reaching");
  disturbance_bound_ = reach.get_double("disturbance_bound_N", Range::non_negative());
  switching_margin_ = reach.get_double("switching_margin", Range::non_negative());
  const double rate = reach.get_double("rate_per_s", 0.0, Range::non_negative());
  reach.finish();
  ConfigBlock layer = block.child("boundary_layer");
  noise_sigmas_ = layer.get_double("noise_sigmas", Range::non_negative());
  sample_factor_ = layer.get_double("sample_factor", Range::non_negative());
  const double phi_min = layer.get_double("min_width", Range::positive());
  layer.finish();
  ConfigBlock est = block.child("estimator");
  estimator_.configure(est, context);
  est.finish();
  block.finish();

  // Sliding poles from the LQR design on (Q, R): its slow (dominant) pair stays, its fast pair is replaced by one
  // real pole at minus its modulus; the reaching rate q defaults to the same modulus (the fourth pole).
  const control::LqrDesign lqr = control::design_lqr(plant_.A, plant_.B, Q_, Eigen::MatrixXd::Constant(1, 1, R_));
  const Eigen::VectorXcd& p = lqr.care.closed_loop_poles;  // sorted by real part: fastest first
  Eigen::Index slow = 0;
  for (Eigen::Index i = 1; i < p.size(); ++i)
    if (std::abs(p(i)) < std::abs(p(slow))) slow = i;
  Eigen::VectorXcd sp(3);
  Eigen::Index fastest = 0;
  for (Eigen::Index i = 1; i < p.size(); ++i)
    if (std::abs(p(i)) > std::abs(p(fastest))) fastest = i;
  if (std::abs(p(slow).imag()) > 0.0) {
    sp(0) = p(slow);
    sp(1) = std::conj(p(slow));
  } else {
    // Real slow pole: keep the two slowest real poles if they exist, else the slow one and the next.
    Eigen::VectorXd mags = p.cwiseAbs();
    std::vector<Eigen::Index> order(p.size());
    for (Eigen::Index i = 0; i < p.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return mags(a) < mags(b); });
    if (std::abs(p(order[1]).imag()) > 0.0)
      throw control::DesignError("smc: cannot take the two slowest LQR poles without splitting a complex pair");
    sp(0) = p(order[0]);
    sp(1) = p(order[1]);
  }
  const double fast = std::abs(p(fastest));
  sp(2) = std::complex<double>(-fast, 0.0);
  sliding_poles_ = sp;
  S_ = control::sliding_surface(plant_.A, plant_.B, sliding_poles_);
  SA_ = S_ * plant_.A;
  q_ = rate > 0.0 ? rate : fast;
  k_ = (1.0 + switching_margin_) * disturbance_bound_ * std::abs((S_ * plant_.B)(0, 0));
  // Boundary layer: wide enough that the sensor noise seen through the estimator (sigma_s) does not switch u, and
  // that one control period of the full switching rate (k dt) stays inside it.
  const Eigen::Matrix4d P = estimator_.noise_covariance(context.noise_std);
  sigma_s_ = std::sqrt(std::max(0.0, (S_ * P * S_.transpose())(0, 0)));
  phi_ = std::max({noise_sigmas_ * sigma_s_, sample_factor_ * k_ * context.control_period_s, phi_min});

  // Inside the layer the law is linear: u = -(S A + (q + k / phi) S) x_hat. Check that loop, sampled.
  warnings_.clear();
  const Eigen::RowVector4d F = SA_ + (q_ + k_ / phi_) * S_;
  layer_spectral_radius_ = control::spectral_radius(control::sampled_closed_loop_matrix(
      estimator_.measured_plant(), estimator_.feedback_controller(F), context.control_period_s));
  if (!(layer_spectral_radius_ < 1.0))
    warnings_.push_back("inside the boundary layer the sampled loop is unstable (spectral radius " +
                        std::to_string(layer_spectral_radius_) + "): widen the layer (sample_factor)");
  reset();
}

void SmcController::reset() { estimator_.reset(); }

double SmcController::law(const Eigen::Vector4d& e) const {
  const double s = S_.dot(e);
  return -SA_.dot(e) - q_ * s - k_ * std::clamp(s / phi_, -1.0, 1.0);
}

StepStatus SmcController::compute(const StepInput& input, double& u_N) {
  return estimator_.control_step(input, u_max_N_, [this](const Eigen::Vector4d& e) { return law(e); }, u_N);
}

DesignReport SmcController::design_report() const {
  DesignReport r;
  r.gains.emplace_back("S", Eigen::MatrixXd(S_));
  r.gains.emplace_back("SA", Eigen::MatrixXd(SA_));
  r.gains.emplace_back("sliding_poles", control::poles_re_im(sliding_poles_));
  r.gains.emplace_back("surface_Q", Eigen::MatrixXd(Q_));
  r.gains.emplace_back("surface_R", Eigen::MatrixXd::Constant(1, 1, R_));
  estimator_.report(r);
  r.scalars.emplace_back("reaching_rate_per_s", q_);
  r.scalars.emplace_back("switching_gain_N", k_);
  r.scalars.emplace_back("boundary_layer", phi_);
  r.scalars.emplace_back("sigma_s_noise", sigma_s_);
  r.scalars.emplace_back("layer_sampled_loop_spectral_radius", layer_spectral_radius_);
  r.warnings = warnings_;
  return r;
}

}  // namespace ipbench::controllers
