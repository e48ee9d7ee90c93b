#pragma once
// Fuzzy sliding-mode control: sliding surface on (x, x_dot, theta, theta_dot), equivalent control, linear
// reaching law, boundary-layer switching term whose gain is scaled by a fuzzy system (fuzzylite) and adapted
// on line; after Chen & Chen 1998 (paper ref. [18]). The state comes from a steady-state Kalman filter.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "controllers/common/kalman_estimator.hpp"
#include "controllers/fsmc/fsmc_law.hpp"
#include "controllers/fuzzy/fuzzy_engine.hpp"

namespace ipbench::controllers {

/// The embedded default rule base of the switching-gain scheduler (controllers/fsmc/gain_rules.fll).
RuleBaseSource builtin_fsmc_rule_base();

/// Switching-term parameters.
struct FsmcSwitching {
  double boundary_layer = 1.0;   ///< phi: width of the boundary layer in s units [N s]
  double gain_min_N = 0.1;       ///< bounds of the adapted switching gain alpha
  double gain_max_N = 1.0;
  double adaptation_rate_Nps = 1.0;  ///< gamma of alpha' = gamma (|s| / phi - 1)
  bool fuzzy_gain = true;        ///< false: kappa = 1 (plain adaptive boundary-layer SMC)
};

/// One step of the switching-gain adaptation law: alpha' = gamma (|s| / phi - 1), forward Euler over the
/// period, projected onto [gain_min_N, gain_max_N]. Outside the layer the gain grows, inside it decays.
double fsmc_adapt_gain(double alpha, double s, const FsmcSwitching& sw, double period_s);

/// s = c (x_hat - x_ref e1) with c B = 1 (so ds/dt = u + F + c A x on the linear model);
/// u = -(c A + eta c)(x_hat - x_ref e1) - alpha kappa(s / phi, s_dot / (eta phi)) sat(s / phi),
/// kappa in [0, 1] from the fuzzy rule base, s_dot the backward difference of s over the period,
/// alpha adapted by fsmc_adapt_gain.
class FsmcController final : public Controller {
 public:
  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  DesignReport design_report() const override;

  double switching_gain() const { return alpha_; }
  double last_s() const { return s_prev_; }
  double last_kappa() const { return kappa_; }
  const Eigen::RowVector4d& surface() const { return c_; }
  /// kappa of the rule base at normalized (s / phi, s_dot / (eta phi)), for tests.
  double kappa(double s_n, double s_dot_n);

 private:
  Eigen::Matrix<double, 3, 2> poles_ri_ = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::RowVector4d c_ = Eigen::RowVector4d::Zero(), K_ = Eigen::RowVector4d::Zero();
  double eta_ = 1.0;
  FsmcSwitching sw_;
  FuzzyEngine engine_;
  std::string rule_base_name_;
  KalmanEstimator estimator_;
  double u_max_N_ = 0.0, period_s_ = 0.01;
  int num_outputs_ = 0;
  double alpha_ = 0.0, s_prev_ = 0.0, kappa_ = 0.0;
  bool first_ = true;
  control::StateSpace plant_;
  Eigen::VectorXcd linear_poles_;
  std::vector<std::string> warnings_;
};

}  // namespace ipbench::controllers
