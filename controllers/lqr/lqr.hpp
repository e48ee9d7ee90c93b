#pragma once
// LQR state feedback on a steady-state Kalman estimate (LQG), after Kumar & Jerome 2013 (paper ref. [9]).
#include <Eigen/Dense>

#include "api/controller.hpp"
#include "controllers/common/kalman_estimator.hpp"

namespace ipbench::controllers {

/// u = -K (x_hat - x_ref), K from the continuous CARE; x_hat from KalmanEstimator (a continuous steady-state
/// Kalman filter on the measured outputs, run exactly discretized at the control period).
class LqrController final : public Controller {
 public:
  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  bool reads_true_state() const override { return ideal_full_state_; }
  DesignReport design_report() const override;

 private:
  Eigen::RowVector4d K_ = Eigen::RowVector4d::Zero();  // [N per unit state]
  Eigen::Matrix4d Q_ = Eigen::Matrix4d::Identity();
  double R_ = 1.0;
  bool ideal_full_state_ = false;
  double u_max_N_ = 0.0;
  KalmanEstimator estimator_;  // designed only when !ideal_full_state_
  control::StateSpace plant_;
  Eigen::MatrixXd C_;
  int num_outputs_ = 0;
  std::vector<std::string> warnings_;
  Eigen::VectorXcd regulator_poles_;
};

}  // namespace ipbench::controllers
