#include "controllers/fuzzy/fuzzy.hpp"

#include <algorithm>
#include <cmath>

#include "control/lti.hpp"
#include "fuzzy_rules_fll.hpp"

namespace ipbench::controllers {
namespace {

int output_position(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace

RuleBaseSource builtin_fuzzy_rule_base() { return {fuzzy_rules_fll, "controllers/fuzzy/rules.fll"}; }

Eigen::Matrix<double, 2, 4> fuzzy_jacobian_at_origin(FuzzyEngine& engine, double h) {
  Eigen::Matrix<double, 2, 4> J;
  double in[4] = {0, 0, 0, 0}, up[2], dn[2];
  for (int i = 0; i < 4; ++i) {
    in[i] = h;
    engine.evaluate(in, up);
    in[i] = -h;
    engine.evaluate(in, dn);
    in[i] = 0.0;
    for (int o = 0; o < 2; ++o) J(o, i) = (up[o] - dn[o]) / (2 * h);
  }
  return J;
}

Eigen::RowVector4d fuzzy_small_signal_gain(const Eigen::Matrix<double, 2, 4>& J, const FuzzyScaling& s) {
  // du/d(normalized input i) = G_p J(0, i) + G_c J(1, i); inputs in rule-base order theta, theta_dot, x, x_dot.
  const Eigen::RowVector4d g = s.pendulum_N * J.row(0) + s.cart_N * J.row(1);
  return -Eigen::RowVector4d(g(2) / s.x_m, g(3) / s.x_dot_mps, g(0) / s.theta_rad, g(1) / s.theta_dot_radps);
}

void FuzzyController::configure(ConfigBlock& block, const ControllerContext& context) {
  require_cartpole_states(block, context);
  const std::string rule_base = block.get_string("rule_base");
  FuzzyScaling s;
  ConfigBlock uni = block.child("universes");
  s.theta_rad = uni.get_double("theta_rad", Range::positive());
  s.theta_dot_radps = uni.get_double("theta_dot_radps", Range::positive());
  s.x_m = uni.get_double("x_m", Range::positive());
  s.x_dot_mps = uni.get_double("x_dot_mps", Range::positive());
  uni.finish();
  ConfigBlock gains = block.child("output_gains");
  s.pendulum_N = gains.get_double("pendulum_N", Range::positive());
  s.cart_N = gains.get_double("cart_N", Range::non_negative());
  gains.finish();
  ConfigBlock df = block.child("derivative_filter");
  tf_theta_s_ = df.get_double("theta_s", Range::positive());
  tf_x_s_ = df.get_double("x_s", Range::positive());
  df.finish();
  block.finish();

  num_outputs_ = static_cast<int>(context.output_names.size());
  theta_index_ = output_position(context.output_names, "theta");
  x_index_ = output_position(context.output_names, "x");
  if (theta_index_ < 0 || x_index_ < 0)
    throw ConfigError(block.where("rule_base") + ": fuzzy needs x and theta among sensors.outputs");
  const RuleBaseSource src = read_rule_base(rule_base, builtin_fuzzy_rule_base(), block.where("rule_base"));
  try {
    engine_.load(src, kFuzzyInputs, kFuzzyOutputs);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) + " (rule_base from " + block.where("rule_base") + ")");
  }
  rule_base_name_ = src.name;
  scaling_ = s;
  u_max_N_ = context.u_max_N;
  period_s_ = context.control_period_s;
  d_theta_.configure(tf_theta_s_, period_s_);
  d_x_.configure(tf_x_s_, period_s_);

  // The rule base must push the right way near the origin: against theta and theta_dot on the pendulum output,
  // with x and x_dot on the cart output (the pole has to lean toward the cart's target first).
  jacobian_ = fuzzy_jacobian_at_origin(engine_);
  const char* names[4] = {"theta", "theta_dot", "x", "x_dot"};
  for (int i = 0; i < 4; ++i) {
    const int o = i < 2 ? 0 : 1;
    const double slope = jacobian_(o, i);
    const bool ok = i < 2 ? slope < 0.0 : slope > 0.0;
    if (!ok)
      throw ConfigError(src.name + ": rule base: " + kFuzzyOutputs[o] + " must " + (i < 2 ? "decrease" : "increase") +
                        " with " + names[i] + " near 0 (slope " + std::to_string(slope) +
                        "): a positive theta is where a positive force tips the pole, so that sign destabilizes");
  }
  K_small_ = fuzzy_small_signal_gain(jacobian_, s);

  // Small-signal closed loop: the fuzzy law linearized at the origin is a PD cascade on the same filters.
  PidGains g;
  g.kp = K_small_(2);
  g.kd = K_small_(3);
  g.tf_s = tf_theta_s_;
  g.cascade = true;
  g.kp_x = -K_small_(0) / K_small_(2);
  g.kd_x = -K_small_(1) / K_small_(2);
  g.tf_x_s = tf_x_s_;
  const control::StateSpace law = pid_state_space(g);
  control::StateSpace from_y{law.A, Eigen::MatrixXd::Zero(law.A.rows(), num_outputs_), law.C,
                             Eigen::MatrixXd::Zero(1, num_outputs_)};
  from_y.B.col(theta_index_) = law.B.col(1);
  from_y.B.col(x_index_) += law.B.col(0);
  from_y.D(0, theta_index_) = law.D(0, 1);
  from_y.D(0, x_index_) += law.D(0, 0);
  const control::StateSpace plant = control::measured_plant(context.plant, context.output_matrix);
  small_signal_poles_ = control::sorted_eigenvalues(control::closed_loop_matrix(plant, from_y));
  warnings_.clear();
  if (small_signal_poles_(small_signal_poles_.size() - 1).real() > 1e-9)
    warnings_.push_back("the small-signal (linearized at the origin) closed loop is unstable");
  reset();
}

void FuzzyController::reset() {
  d_theta_.reset();
  d_x_.reset();
}

StepStatus FuzzyController::compute(const StepInput& input, double& u_N) {
  if (input.num_outputs != num_outputs_ || !input.y) return StepStatus::failed;
  const double theta = input.y[theta_index_], x = input.y[x_index_] - input.x_ref_m;
  const double theta_dot = d_theta_.step(theta), x_dot = d_x_.step(x);
  const double in[4] = {theta / scaling_.theta_rad, theta_dot / scaling_.theta_dot_radps, x / scaling_.x_m,
                        x_dot / scaling_.x_dot_mps};
  double out[2];
  if (!engine_.evaluate(in, out)) return StepStatus::failed;
  const double u = scaling_.pendulum_N * out[0] + scaling_.cart_N * out[1];
  u_N = saturate_force_N(u, u_max_N_);
  return StepStatus::ok;
}

DesignReport FuzzyController::design_report() const {
  DesignReport r;
  const FuzzyScaling& s = scaling_;
  r.gains.emplace_back("universes_theta_thetadot_x_xdot", Eigen::RowVector4d(s.theta_rad, s.theta_dot_radps, s.x_m, s.x_dot_mps));
  r.gains.emplace_back("output_gains_pendulum_cart_N", Eigen::RowVector2d(s.pendulum_N, s.cart_N));
  r.gains.emplace_back("rule_base_jacobian_at_origin", Eigen::MatrixXd(jacobian_));
  r.gains.emplace_back("small_signal_state_feedback_K", Eigen::MatrixXd(K_small_));
  r.gains.emplace_back("small_signal_closed_loop_poles_re_im", control::poles_re_im(small_signal_poles_));
  r.scalars.emplace_back("theta_derivative_filter_s", tf_theta_s_);
  r.scalars.emplace_back("x_derivative_filter_s", tf_x_s_);
  r.scalars.emplace_back("rules", engine_.num_rules());
  r.warnings = warnings_;
  return r;
}

}  // namespace ipbench::controllers
