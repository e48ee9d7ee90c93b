#pragma once
// LQR state feedback on a steady-state Kalman estimate (LQG), after Kumar & Jerome 2013 (paper ref. [9]).
#include <Eigen/Dense>

#include "api/controller.hpp"

namespace ipbench::controllers {

/// u = -K (x_hat - x_ref), K from the continuous CARE; x_hat from a continuous steady-state Kalman filter on
/// the measured outputs, run exactly discretized (zero-order hold of u and y) at the control period.
class LqrController final : public Controller {
 public:
  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  DesignReport design_report() const override;

 private:
  using MeasVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  using GainY = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 4>;

  Eigen::RowVector4d K_ = Eigen::RowVector4d::Zero();  // [N per unit state]
  Eigen::Matrix4d Q_ = Eigen::Matrix4d::Identity();
  double R_ = 1.0;
  bool ideal_full_state_ = false;
  double u_max_N_ = 0.0;
  // Estimator x_hat[k+1] = Phi x_hat[k] + Gamma_u u[k] + Gamma_y y[k] (ZOH of the continuous filter).
  Eigen::Matrix4d Phi_ = Eigen::Matrix4d::Identity();
  Eigen::Vector4d Gamma_u_ = Eigen::Vector4d::Zero();
  GainY Gamma_y_;
  Eigen::MatrixXd L_;  // continuous Kalman gain, 4 x q (design time only)
  double process_noise_ = 0.0;
  Eigen::MatrixXd measurement_noise_;
  Eigen::Vector4d x_hat_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d x_next_ = Eigen::Vector4d::Zero();
  control::StateSpace plant_;
  Eigen::MatrixXd C_;
  int num_outputs_ = 0;
  std::vector<std::string> warnings_;
  Eigen::VectorXcd estimator_poles_, regulator_poles_;
};

}  // namespace ipbench::controllers
