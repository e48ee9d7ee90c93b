#include "control/lti.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ipbench::control {

DiscreteSystem zoh_discretize(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt_s) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("zoh_discretize: dt_s = " + std::to_string(dt_s) + " must be > 0");
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + m, n + m);
  block.topLeftCorner(n, n) = A * dt_s;
  block.topRightCorner(n, m) = B * dt_s;
  const Eigen::MatrixXd e = block.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

Eigen::MatrixXd continuous_from_discrete(const Eigen::MatrixXd& Ad, double dt_s) {
  if (!(dt_s > 0.0))
    throw std::invalid_argument("continuous_from_discrete: dt_s = " + std::to_string(dt_s) + " must be > 0");
  return Eigen::MatrixXd(Ad.log()) / dt_s;
}

Eigen::MatrixXd closed_loop_matrix(const StateSpace& plant, const StateSpace& controller) {
  const Eigen::Index n = plant.A.rows(), nc = controller.A.rows();
  if (controller.B.cols() != plant.C.rows() || controller.C.rows() != plant.B.cols() ||
      controller.D.rows() != plant.B.cols() || controller.D.cols() != plant.C.rows())
    throw std::invalid_argument("closed_loop_matrix: controller is " + std::to_string(controller.D.cols()) +
                                " in / " + std::to_string(controller.D.rows()) + " out but the plant has " +
                                std::to_string(plant.C.rows()) + " outputs / " + std::to_string(plant.B.cols()) +
                                " inputs");
  Eigen::MatrixXd Acl(n + nc, n + nc);
  Acl.topLeftCorner(n, n) = plant.A + plant.B * controller.D * plant.C;
  if (nc > 0) {
    Acl.topRightCorner(n, nc) = plant.B * controller.C;
    Acl.bottomLeftCorner(nc, n) = controller.B * plant.C;
    Acl.bottomRightCorner(nc, nc) = controller.A;
  }
  return Acl;
}

Eigen::MatrixXd sampled_closed_loop_matrix(const StateSpace& plant, const StateSpace& controller, double dt_s) {
  // Sizes are checked by closed_loop_matrix.
  (void)closed_loop_matrix(plant, controller);
  const Eigen::Index n = plant.A.rows(), nc = controller.A.rows();
  const DiscreteSystem p = zoh_discretize(plant.A, plant.B, dt_s);
  Eigen::MatrixXd M(n + nc, n + nc);
  M.topLeftCorner(n, n) = p.Ad + p.Bd * controller.D * plant.C;
  if (nc > 0) {
    const DiscreteSystem c = zoh_discretize(controller.A, controller.B, dt_s);
    M.topRightCorner(n, nc) = p.Bd * controller.C;
    M.bottomLeftCorner(nc, n) = c.Bd * plant.C;
    M.bottomRightCorner(nc, nc) = c.Ad;
  }
  return M;
}

double spectral_radius(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::VectorXcd sorted_eigenvalues(const Eigen::MatrixXd& M) {
  Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
  std::sort(ev.data(), ev.data() + ev.size(), [](const std::complex<double>& a, const std::complex<double>& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return ev;
}

int controllability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rel_tol) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd ctrb(n, n * m);
  Eigen::MatrixXd block = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    ctrb.middleCols(k * m, m) = block;
    block = A * block;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(ctrb);
  const auto& s = svd.singularValues();
  if (s.size() == 0 || s(0) == 0.0) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s(i) > rel_tol * s(0)) ++rank;
  return rank;
}

int observability_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double rel_tol) {
  return controllability_rank(A.transpose(), C.transpose(), rel_tol);
}

}  // namespace ipbench::control
