#pragma once
// Sliding-mode control on a linear surface in (x, x_dot, theta, theta_dot), after the sliding-mode designs for the
// cart-pole cited by the paper (refs. [16] Wai & Chang 2006, [27] Irfan et al. 2018), on a Kalman estimate.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "controllers/common/kalman_estimator.hpp"

namespace ipbench::controllers {

/// s = S (x_hat - x_ref e_x) with S B = 1 (control::sliding_surface, Ackermann's formula: the motion on s = 0 has
/// the three chosen poles). u = u_eq + u_r: equivalent control u_eq = -S A (x_hat - x_ref e_x) and the reaching law
/// s' = -q s - k sat(s / phi) (constant plus proportional rate, boundary layer phi against chattering).
class SmcController final : public Controller {
 public:
  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  DesignReport design_report() const override;

  /// The sliding control law on a state error e (no estimator): u = -S A e - q s - k sat(s / phi), s = S e.
  double law(const Eigen::Vector4d& e) const;
  const Eigen::RowVector4d& surface() const { return S_; }

 private:
  Eigen::RowVector4d S_ = Eigen::RowVector4d::Zero();
  Eigen::RowVector4d SA_ = Eigen::RowVector4d::Zero();
  Eigen::VectorXcd sliding_poles_;
  Eigen::Matrix4d Q_ = Eigen::Matrix4d::Identity();
  double R_ = 1.0;
  double q_ = 0.0, k_ = 0.0, phi_ = 0.0, sigma_s_ = 0.0;
  double disturbance_bound_ = 1.0, switching_margin_ = 0.5, noise_sigmas_ = 3.0, sample_factor_ = 2.0;
  double u_max_N_ = 0.0;
  double layer_spectral_radius_ = 0.0;
  KalmanEstimator estimator_;
  control::StateSpace plant_;
  std::vector<std::string> warnings_;
};

}  // namespace ipbench::controllers
