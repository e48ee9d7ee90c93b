#pragma once
// PID on the pole angle with an optional outer cart-position loop (cascade), filtered derivatives and
// anti-windup against the actuator limit; after Ghosh, Krishnan & Subudhi 2012 (paper ref. [5]).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "controllers/pid/pid_law.hpp"

namespace ipbench::controllers {

/// The cascade of pid_law.hpp, run as the exact zero-order-hold discretization of its continuous form at the
/// control period (measurements held over the period), with back-calculation or clamping anti-windup on the
/// integral action when the scenario sets control.u_max.
class PidController final : public Controller {
 public:
  enum class AntiWindup { none, back_calculation, clamping };

  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  DesignReport design_report() const override;

  const PidGains& gains() const { return gains_; }
  /// The integral action v [N] (0 without an integral), for tests of the anti-windup.
  double integral_action() const { return states_.integral >= 0 ? z_(states_.integral) : 0.0; }

 private:
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  using MatB = Eigen::Matrix<double, Eigen::Dynamic, 2, 0, 3, 2>;
  using RowC = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, 3>;

  PidGains gains_;
  PidStates states_;
  AntiWindup anti_windup_ = AntiWindup::back_calculation;
  double tracking_time_s_ = 0.0;
  double u_max_N_ = 0.0;
  double period_s_ = 0.01;
  int x_index_ = -1, theta_index_ = -1, num_outputs_ = 0;
  control::StateSpace law_;      // continuous, from [x - x_ref, theta]
  control::StateSpace from_y_;   // continuous, from the measured outputs in ControllerContext order
  Mat Ad_;
  MatB Bd_;
  RowC C_;
  Eigen::RowVector2d D_ = Eigen::RowVector2d::Zero();
  Vec z_, z_next_;
  bool first_ = true;
  std::vector<std::string> warnings_;
};

}  // namespace ipbench::controllers
