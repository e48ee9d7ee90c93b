#pragma once
// Fuzzy PD(-like) control of the pole angle and the cart position with fuzzylite, after Magana & Holzapfel
// 1998 (paper ref. [7]). The rule base is an FLL file (controllers/fuzzy/rules.fll by default, embedded).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "controllers/fuzzy/fuzzy_engine.hpp"
#include "controllers/pid/pid_law.hpp"

namespace ipbench::controllers {

/// Scaling of the fuzzy controller: the physical value at the edge (+-1) of each normalized input universe,
/// and the force [N] of a full (+-1) output of each rule block.
struct FuzzyScaling {
  double theta_rad = 0.05, theta_dot_radps = 0.5, x_m = 0.5, x_dot_mps = 0.5;
  double pendulum_N = 1.0, cart_N = 1.0;
};

/// The four normalized inputs, in the order the rule base declares them.
inline const std::vector<std::string> kFuzzyInputs = {"theta", "theta_dot", "x", "x_dot"};
inline const std::vector<std::string> kFuzzyOutputs = {"u_pendulum", "u_cart"};

/// The embedded default rule base (controllers/fuzzy/rules.fll).
RuleBaseSource builtin_fuzzy_rule_base();

/// Jacobian of the engine's outputs (rows u_pendulum, u_cart) w.r.t. its normalized inputs at 0, by central
/// differences of step h (normalized units).
Eigen::Matrix<double, 2, 4> fuzzy_jacobian_at_origin(FuzzyEngine& engine, double h = 1e-3);

/// Small-signal state-feedback gain u = -K [x, x_dot, theta, theta_dot] of the fuzzy law (ideal derivatives).
Eigen::RowVector4d fuzzy_small_signal_gain(const Eigen::Matrix<double, 2, 4>& jacobian, const FuzzyScaling& s);

/// u = G_pendulum * FLC_pendulum(theta / S_theta, theta_dot_f / S_theta_dot)
///   + G_cart * FLC_cart((x - x_ref) / S_x, x_dot_f / S_x_dot),
/// with (.)_f the filtered derivative of the measurement (pid_law.hpp's FilteredDerivative) and the
/// inputs clamped to the universes by the rule base (lock-range).
class FuzzyController final : public Controller {
 public:
  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  DesignReport design_report() const override;

  const FuzzyScaling& scaling() const { return scaling_; }

 private:
  FuzzyEngine engine_;
  FuzzyScaling scaling_;
  double tf_theta_s_ = 0.02, tf_x_s_ = 0.02, u_max_N_ = 0.0, period_s_ = 0.01;
  FilteredDerivative d_theta_, d_x_;
  int x_index_ = -1, theta_index_ = -1, num_outputs_ = 0;
  Eigen::Matrix<double, 2, 4> jacobian_ = Eigen::Matrix<double, 2, 4>::Zero();
  Eigen::RowVector4d K_small_ = Eigen::RowVector4d::Zero();
  Eigen::VectorXcd small_signal_poles_;
  std::string rule_base_name_;
  std::vector<std::string> warnings_;
};

}  // namespace ipbench::controllers
