#include "controllers/fsmc/fsmc_law.hpp"

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::controllers {

Eigen::RowVector4d sliding_surface(const Eigen::Matrix4d& A, const Eigen::Vector4d& B, const Eigen::Vector3cd& poles) {
  Eigen::Matrix4d ctrb;
  ctrb << B, A * B, A * A * B, A * A * A * B;
  Eigen::FullPivLU<Eigen::Matrix4d> lu(ctrb);
  if (!lu.isInvertible()) throw control::DesignError("fsmc: (A, B) is not controllable, no sliding surface");
  const Eigen::RowVector4d e = Eigen::RowVector4d(0, 0, 0, 1) * lu.inverse();
  Eigen::Matrix4cd p = Eigen::Matrix4cd::Identity();
  for (int i = 0; i < 3; ++i) p = p * (A.cast<std::complex<double>>() - poles(i) * Eigen::Matrix4cd::Identity());
  return (e.cast<std::complex<double>>() * p).real();
}

Eigen::RowVector4d fsmc_linear_gain(const Eigen::Matrix4d& A, const Eigen::RowVector4d& c, double eta) {
  return c * A + eta * c;
}

DiscreteEstimator design_discrete_estimator(const control::StateSpace& plant, const Eigen::MatrixXd& C,
                                            double process_noise, const Eigen::MatrixXd& measurement_noise,
                                            double period_s) {
  const control::KalmanDesign kf = control::design_kalman(
      plant.A, plant.B, C, Eigen::MatrixXd::Constant(1, 1, process_noise), measurement_noise);
  DiscreteEstimator d;
  d.L = kf.L;
  d.poles = kf.fare.closed_loop_poles;
  const Eigen::Index q = C.rows();
  Eigen::MatrixXd inputs(4, 1 + q);
  inputs << plant.B, kf.L;
  const control::DiscreteSystem z = control::zoh_discretize(plant.A - kf.L * C, inputs, period_s);
  d.Phi = z.Ad;
  d.Gamma_u = z.Bd.col(0);
  d.Gamma_y = z.Bd.rightCols(q);
  return d;
}

}  // namespace ipbench::controllers
