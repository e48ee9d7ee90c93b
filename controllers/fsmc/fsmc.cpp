#include "controllers/fsmc/fsmc.hpp"

#include <algorithm>
#include <cmath>

#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "fsmc_gain_rules_fll.hpp"

namespace ipbench::controllers {

RuleBaseSource builtin_fsmc_rule_base() { return {fsmc_gain_rules_fll, "controllers/fsmc/gain_rules.fll"}; }

double fsmc_adapt_gain(double alpha, double s, const FsmcSwitching& sw, double period_s) {
  const double next = alpha + period_s * sw.adaptation_rate_Nps * (std::abs(s) / sw.boundary_layer - 1.0);
  return std::clamp(next, sw.gain_min_N, sw.gain_max_N);
}

void FsmcController::configure(ConfigBlock& block, const ControllerContext& context) {
  require_cartpole_states(block, context);
  poles_ri_ = block.get_matrix("sliding_poles", 3, 2);
  eta_ = block.get_double("reaching_rate_per_s", Range::positive());
  ConfigBlock sw = block.child("switching");
  FsmcSwitching s;
  s.boundary_layer = sw.get_double("boundary_layer_Ns", Range::positive());
  s.gain_min_N = sw.get_double("gain_min_N", Range::non_negative());
  s.gain_max_N = sw.get_double("gain_max_N", Range::non_negative());
  if (s.gain_max_N < s.gain_min_N) sw.fail("gain_max_N", "a number >= gain_min_N (" + std::to_string(s.gain_min_N) + ")");
  s.adaptation_rate_Nps = sw.get_double("adaptation_rate_Nps", Range::non_negative());
  s.fuzzy_gain = sw.get_bool("fuzzy_gain", true);
  sw.finish();
  const std::string rule_base = block.get_string("rule_base");
  ConfigBlock est = block.child("estimator");
  plant_ = context.plant;
  num_outputs_ = static_cast<int>(context.output_matrix.rows());
  estimator_.read_settings(est, num_outputs_);
  est.finish();
  block.finish();

  // Sliding poles: stable, and complex ones in conjugate pairs (c must be real).
  Eigen::Vector3cd poles;
  for (int i = 0; i < 3; ++i) poles(i) = {poles_ri_(i, 0), poles_ri_(i, 1)};
  for (int i = 0; i < 3; ++i) {
    if (!(poles(i).real() < 0.0)) block.fail("sliding_poles", "three [re, im] pairs with re < 0 (stable sliding motion)");
    if (poles(i).imag() != 0.0) {
      bool paired = false;
      for (int j = 0; j < 3; ++j)
        if (j != i && std::abs(poles(j) - std::conj(poles(i))) < 1e-12 * (1 + std::abs(poles(i)))) paired = true;
      if (!paired) block.fail("sliding_poles", "complex poles in conjugate pairs");
    }
  }
  const Eigen::Matrix4d A = plant_.A;
  const Eigen::Vector4d B = plant_.B.col(0);
  c_ = control::sliding_surface(plant_.A, plant_.B, poles);
  K_ = fsmc_linear_gain(A, c_, eta_);
  sw_ = s;
  estimator_.design(context);
  u_max_N_ = context.u_max_N;
  period_s_ = context.control_period_s;

  const RuleBaseSource src = read_rule_base(rule_base, builtin_fsmc_rule_base(), block.where("rule_base"));
  try {
    engine_.load(src, {"s", "s_dot"}, {"gain"});
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) + " (rule_base from " + block.where("rule_base") + ")");
  }
  rule_base_name_ = src.name;
  // kappa scales a gain: it must stay in [0, 1] over the inputs' ranges.
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const double sn = engine_.input_min(0) + (engine_.input_max(0) - engine_.input_min(0)) * i / 20.0;
      const double dn = engine_.input_min(1) + (engine_.input_max(1) - engine_.input_min(1)) * j / 20.0;
      const double k = kappa(sn, dn);
      if (!(k >= -1e-9 && k <= 1.0 + 1e-9))
        throw ConfigError(src.name + ": rule base: the gain output must stay in [0, 1], got " + std::to_string(k) +
                          " at s = " + std::to_string(sn) + ", s_dot = " + std::to_string(dn));
    }

  // The linear part's closed loop (plant + estimator + u = -K x_hat); the switching term vanishes on s = 0.
  const Eigen::MatrixXd& L = estimator_.L();
  const Eigen::MatrixXd& C = context.output_matrix;
  Eigen::MatrixXd Acl(8, 8);
  Acl << A, -plant_.B * K_, L * C, A - plant_.B * K_ - L * C;
  linear_poles_ = control::sorted_eigenvalues(Acl);
  warnings_.clear();
  if (std::abs((c_ * B)(0) - 1.0) > 1e-6)
    warnings_.push_back("sliding surface: c B = " + std::to_string((c_ * B)(0)) + " (expected 1)");
  reset();
}

double FsmcController::kappa(double s_n, double s_dot_n) {
  const double in[2] = {s_n, s_dot_n};
  double out = 1.0;
  if (!engine_.evaluate(in, &out)) return std::nan("");
  return out;
}

void FsmcController::reset() {
  estimator_.reset();
  alpha_ = sw_.gain_min_N;
  s_prev_ = 0.0;
  kappa_ = 0.0;
  first_ = true;
}

StepStatus FsmcController::compute(const StepInput& input, double& u_N) {
  if (input.num_outputs != num_outputs_ || !input.y) return StepStatus::failed;
  Eigen::Vector4d xt = estimator_.estimate();
  xt(0) -= input.x_ref_m;
  const double s = c_.dot(xt);
  const double s_dot = first_ ? 0.0 : (s - s_prev_) / period_s_;
  first_ = false;
  const double phi = sw_.boundary_layer;
  kappa_ = sw_.fuzzy_gain ? kappa(s / phi, s_dot / (eta_ * phi)) : 1.0;
  if (!std::isfinite(kappa_)) return StepStatus::failed;
  const double u = -K_.dot(xt) - alpha_ * kappa_ * std::clamp(s / phi, -1.0, 1.0);
  if (!std::isfinite(u)) return StepStatus::failed;
  const double u_applied = saturate_force_N(u, u_max_N_);
  alpha_ = fsmc_adapt_gain(alpha_, s, sw_, period_s_);
  s_prev_ = s;
  // The estimator sees the force the actuator really applies.
  estimator_.update(input.y, u_applied);
  u_N = u_applied;
  return StepStatus::ok;
}

DesignReport FsmcController::design_report() const {
  DesignReport r;
  r.gains.emplace_back("sliding_surface_c", Eigen::MatrixXd(c_));
  r.gains.emplace_back("sliding_poles_re_im", Eigen::MatrixXd(poles_ri_));
  r.gains.emplace_back("linear_part_K", Eigen::MatrixXd(K_));
  r.gains.emplace_back("L", estimator_.L());
  r.gains.emplace_back("linear_part_closed_loop_poles_re_im", control::poles_re_im(linear_poles_));
  r.scalars.emplace_back("reaching_rate_per_s", eta_);
  r.scalars.emplace_back("boundary_layer_Ns", sw_.boundary_layer);
  r.scalars.emplace_back("gain_min_N", sw_.gain_min_N);
  r.scalars.emplace_back("gain_max_N", sw_.gain_max_N);
  r.scalars.emplace_back("adaptation_rate_Nps", sw_.adaptation_rate_Nps);
  r.scalars.emplace_back("fuzzy_gain", sw_.fuzzy_gain ? 1.0 : 0.0);
  r.scalars.emplace_back("process_noise", estimator_.process_noise());
  r.warnings = warnings_;
  return r;
}

}  // namespace ipbench::controllers
