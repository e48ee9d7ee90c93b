#pragma once
// Backstepping LQG, after Patra, Biswal & Rout 2019 (paper ref. [19]): a Kalman filter (the LQG estimator), an LQR
// outer loop and integrator backstepping through the pendulum. README.md says what [19] gives and what we chose.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "controllers/common/kalman_estimator.hpp"

namespace ipbench::controllers {

/// Coordinates xi = T x = [zeta, eta, theta, omega], zeta = x - lambda theta, eta = x_dot - lambda theta_dot,
/// lambda = B(1) / B(3) (= (I + m l^2) / (m l)): eta does not see u, and on the linear model
/// zeta' = eta, eta' = -g theta, theta' = omega, omega' = a^T x + b u is a strict-feedback chain.
/// 1. LQR on (zeta, eta) with theta as its input gives theta_des = -Ko [zeta; eta] and V1 = xi_o^T Po xi_o.
/// 2. z3 = theta - theta_des, virtual control alpha = theta_des' - c3 z3 - Bo^T Po xi_o / Ro for omega.
/// 3. z4 = omega - alpha; u makes z4' = -z3 - c4 z4, so V = V1 + Ro (z3^2 + z4^2) has
///    V' = -xi_o^T (Qo + Ko^T Ro Ko) xi_o - 2 Ro (c3 z3^2 + c4 z4^2).
/// The last step uses the linear model (`last_step: linear`, an LTI controller) or the nonlinear cart-pole
/// (`last_step: nonlinear`) for omega'.
class BlqgController final : public Controller {
 public:
  void configure(ConfigBlock& block, const ControllerContext& context) override;
  void reset() override;
  StepStatus compute(const StepInput& input, double& u_N) override;
  DesignReport design_report() const override;

  /// The control law on a state error e = x - x_ref e_x (no estimator).
  double law(const Eigen::Vector4d& e) const;
  /// u = -K e: the linear law (and the linearization of the nonlinear one about upright).
  const Eigen::RowVector4d& K() const { return K_; }
  const Eigen::Matrix4d& T() const { return T_; }
  /// V = xi^T W xi in xi coordinates (the backstepping Lyapunov function), and the (Qo, Ro, Po, Ko, c3, c4) used.
  Eigen::Matrix4d lyapunov_matrix() const;
  const Eigen::RowVector4d& z3_row() const { return r_z3_; }  ///< z3 = z3_row xi
  const Eigen::RowVector4d& z4_row() const { return r_z4_; }  ///< z4 = z4_row xi
  const Eigen::RowVector2d& Ko() const { return Ko_; }
  const Eigen::Matrix2d& Po() const { return Po_; }
  const Eigen::Matrix2d& Qo() const { return Qo_; }
  double Ro() const { return Ro_; }
  double c3() const { return c3_; }
  double c4() const { return c4_; }
  bool nonlinear() const { return nonlinear_; }
  /// Rigid-body constants identified from the linear model for the nonlinear last step.
  struct Identified {
    double total_mass_kg, ml_kgm, lambda_m, damping_Nspm, gravity_mps2;
  };
  Identified identified() const { return {mass_, ml_, lambda_, damping_, gravity_}; }

 private:
  Eigen::Matrix2d Qo_ = Eigen::Matrix2d::Identity(), Po_ = Eigen::Matrix2d::Identity();
  Eigen::RowVector2d Ko_ = Eigen::RowVector2d::Zero();
  double Ro_ = 1.0, c3_ = 1.0, c4_ = 1.0;
  double theta_budget_ = 0.01, disturbance_bound_ = 1.0;
  bool nonlinear_ = true;
  Eigen::Matrix4d T_ = Eigen::Matrix4d::Identity(), Axi_ = Eigen::Matrix4d::Zero();
  // Rows over xi: z3 = r_z3 xi, z4 = r_z4 xi, and the u-free part of the law.
  Eigen::RowVector4d r_z3_ = Eigen::RowVector4d::Zero(), r_z4_ = Eigen::RowVector4d::Zero();
  Eigen::RowVector4d r_alpha_dot_ = Eigen::RowVector4d::Zero();  // alpha' (no u in it)
  Eigen::RowVector4d K_ = Eigen::RowVector4d::Zero();            // linear law over x: u = -K e
  double b4_ = 1.0, beta_ = 0.0;
  // Nonlinear cart-pole identified from the linear model: total mass, m l, lambda, b, g.
  double mass_ = 0.0, ml_ = 0.0, lambda_ = 0.0, damping_ = 0.0, gravity_ = 0.0;
  double u_max_N_ = 0.0;
  double sampled_radius_ = 0.0;
  KalmanEstimator estimator_;
  control::StateSpace plant_;
  Eigen::MatrixXd C_;
  std::vector<std::string> warnings_;
};

}  // namespace ipbench::controllers
