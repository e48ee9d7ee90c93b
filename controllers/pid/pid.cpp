#include "controllers/pid/pid.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "control/lti.hpp"

namespace ipbench::controllers {
namespace {

int output_position(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return "[" + s + "]";
}

}  // namespace

void PidController::configure(ConfigBlock& block, const ControllerContext& context) {
  require_cartpole_states(block, context);
  PidGains g;
  g.cascade = block.get_bool("cascade", true);
  ConfigBlock th = block.child("theta_loop");
  g.kp = th.get_double("kp", Range::positive());
  g.ki = th.get_double("ki", Range::non_negative());
  g.kd = th.get_double("kd", Range::non_negative());
  g.tf_s = th.get_double("derivative_filter_s", Range::positive());
  th.finish();
  ConfigBlock cart = block.child("cart_loop");
  g.kp_x = cart.get_double("kp", Range::non_negative());
  g.kd_x = cart.get_double("kd", Range::non_negative());
  g.tf_x_s = cart.get_double("derivative_filter_s", Range::positive());
  cart.finish();
  ConfigBlock aw = block.child("anti_windup");
  const std::string method = aw.get_string("method", {"back_calculation", "clamping", "none"});
  const double tracking = aw.get_double("tracking_time_s", Range::non_negative());
  aw.finish();
  block.finish();

  anti_windup_ = method == "back_calculation" ? AntiWindup::back_calculation
                 : method == "clamping"       ? AntiWindup::clamping
                                              : AntiWindup::none;
  // Astrom & Hagglund's rule of thumb Tt = sqrt(Ti Td) = sqrt(kd / ki) when 0 ("auto"); Ti without Td.
  tracking_time_s_ = tracking > 0.0 ? tracking
                     : g.ki > 0.0   ? (g.kd > 0.0 ? std::sqrt(g.kd / g.ki) : g.kp / g.ki)
                                    : 0.0;
  gains_ = g;
  states_ = pid_states(g);
  u_max_N_ = context.u_max_N;
  period_s_ = context.control_period_s;
  num_outputs_ = static_cast<int>(context.output_names.size());
  theta_index_ = output_position(context.output_names, "theta");
  x_index_ = output_position(context.output_names, "x");
  if (theta_index_ < 0)
    throw ConfigError(block.where("theta_loop") + ": pid needs theta among sensors.outputs, got " +
                      joined(context.output_names));
  if (g.cascade && x_index_ < 0)
    throw ConfigError(block.where("cascade") + ": the cart loop needs x among sensors.outputs, got " +
                      joined(context.output_names) + " (or set cascade: false)");

  law_ = pid_state_space(g);
  const int n = states_.count;
  from_y_.A = law_.A;
  from_y_.B = Eigen::MatrixXd::Zero(n, num_outputs_);
  from_y_.C = law_.C;
  from_y_.D = Eigen::MatrixXd::Zero(1, num_outputs_);
  from_y_.B.col(theta_index_) = law_.B.col(1);
  from_y_.D(0, theta_index_) = law_.D(0, 1);
  if (g.cascade) {
    from_y_.B.col(x_index_) += law_.B.col(0);
    from_y_.D(0, x_index_) += law_.D(0, 0);
  }
  if (n > 0) {
    const control::DiscreteSystem d = control::zoh_discretize(law_.A, law_.B, period_s_);
    Ad_ = d.Ad;
    Bd_ = d.Bd;
  } else {
    Ad_.resize(0, 0);
    Bd_.resize(0, 2);
  }
  C_ = law_.C;
  D_ = law_.D;

  warnings_.clear();
  if (!g.cascade)
    warnings_.push_back("cascade: false: the cart position is not fed back, so the plant's pole at s = 0 stays in "
                        "the closed loop (the cart drifts after a disturbance)");
  const Eigen::VectorXcd cl = control::sorted_eigenvalues(
      control::closed_loop_matrix(control::measured_plant(context.plant, context.output_matrix), from_y_));
  if (cl.size() > 0 && cl(cl.size() - 1).real() > 1e-9)
    warnings_.push_back("the closed loop of the linear design model is unstable (largest real part " +
                        std::to_string(cl(cl.size() - 1).real()) + " 1/s)");
  reset();
}

void PidController::reset() {
  z_ = Vec::Zero(states_.count);
  z_next_ = Vec::Zero(states_.count);
  first_ = true;
}

StepStatus PidController::compute(const StepInput& input, double& u_N) {
  if (input.num_outputs != num_outputs_ || !input.y) return StepStatus::failed;
  const Eigen::Vector2d w(gains_.cascade ? input.y[x_index_] - input.x_ref_m : 0.0, input.y[theta_index_]);
  if (first_) {
    // Bumpless start: the derivative filters start at the first measurement, not at zero.
    if (states_.theta_filter >= 0) z_(states_.theta_filter) = w(1);
    if (states_.x_filter >= 0) z_(states_.x_filter) = w(0);
    first_ = false;
  }
  double u = D_.dot(w);
  if (states_.count > 0) u += C_.dot(z_);
  if (!std::isfinite(u)) return StepStatus::failed;
  const double u_sat = saturate_force_N(u, u_max_N_);
  if (states_.count > 0) {
    z_next_.noalias() = Ad_ * z_;
    z_next_.noalias() += Bd_ * w;
    const int i = states_.integral;
    if (i >= 0 && u_sat != u) {
      if (anti_windup_ == AntiWindup::back_calculation)
        z_next_(i) += period_s_ / tracking_time_s_ * (u_sat - u);
      else if (anti_windup_ == AntiWindup::clamping && (z_next_(i) - z_(i)) * (u - u_sat) > 0.0)
        z_next_(i) = z_(i);  // conditional integration: stop integrating further into the limit
    }
    z_ = z_next_;
  }
  u_N = u_sat;
  return StepStatus::ok;
}

DesignReport PidController::design_report() const {
  DesignReport r;
  const PidGains& g = gains_;
  r.gains.emplace_back("theta_loop_kp_ki_kd", Eigen::RowVector3d(g.kp, g.ki, g.kd));
  r.gains.emplace_back("cart_loop_kp_kd", Eigen::RowVector2d(g.cascade ? g.kp_x : 0.0, g.cascade ? g.kd_x : 0.0));
  r.gains.emplace_back("equivalent_state_feedback_K", Eigen::MatrixXd(pid_equivalent_state_feedback(g)));
  r.scalars.emplace_back("theta_derivative_filter_s", g.tf_s);
  r.scalars.emplace_back("cart_derivative_filter_s", g.tf_x_s);
  r.scalars.emplace_back("cascade", g.cascade ? 1.0 : 0.0);
  r.scalars.emplace_back("anti_windup_tracking_time_s", tracking_time_s_);
  r.scalars.emplace_back("control_period_s", period_s_);
  r.state_space = from_y_;
  r.warnings = warnings_;
  if (std::isfinite(u_max_N_) && g.ki > 0.0 && anti_windup_ == AntiWindup::none)
    r.warnings.push_back("anti_windup: none with a finite control.u_max: the integral winds up in saturation");
  return r;
}

}  // namespace ipbench::controllers
