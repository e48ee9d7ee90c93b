#pragma once
// H-infinity output feedback (SLICOT SB10FD with gamma iteration), after Lambrechts et al. (paper ref. [15]).
#include <Eigen/Dense>

#include "api/controller.hpp"
#include "control/hinf.hpp"

namespace ipbench::controllers {

/// Central H-infinity controller u = K(s) y for the generalized plant
///   x' = A x + W^1/2 B d + B u,   z = [Q^1/2 x; R^1/2 u],   y = C x + V^1/2 n,   w = [d; n],
/// synthesized at gamma = (1 + gamma_margin) gamma_opt and run as its zero-order-hold discretization.
class HinfController final : public Controller {
 public:
  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  DesignReport design_report() const override;

  /// The generalized plant of the weights above (for tests).
  static control::GeneralizedPlant generalized_plant(const control::StateSpace& plant, const Eigen::MatrixXd& C,
                                                     const Eigen::Matrix4d& Q, double R, double W,
                                                     const Eigen::MatrixXd& V);

 private:
  using MeasVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  using GainY = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, 4>;
  using RowY = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, 4>;

  Eigen::Matrix4d Q_ = Eigen::Matrix4d::Identity();
  double R_ = 1.0, W_ = 1.0;
  Eigen::MatrixXd V_;
  double margin_ = 0.1, rel_tol_ = 1e-3;
  control::HinfDesign design_;
  control::StateSpace plant_;
  Eigen::MatrixXd C_;
  int num_outputs_ = 0;
  double sampled_radius_ = 0.0;
  std::vector<std::string> warnings_;
  // Discrete controller: xk[k+1] = Ad xk[k] + Bd y[k], u[k] = Ck xk[k] + Dk y[k].
  Eigen::Matrix4d Ad_ = Eigen::Matrix4d::Zero();
  GainY Bd_;
  Eigen::RowVector4d Ck_ = Eigen::RowVector4d::Zero();
  RowY Dk_;
  Eigen::Vector4d xk_ = Eigen::Vector4d::Zero(), xk_next_ = Eigen::Vector4d::Zero();
};

}  // namespace ipbench::controllers
