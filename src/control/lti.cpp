#include "control/lti.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "control/riccati.hpp"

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

Eigen::MatrixXd discrete_closed_loop_matrix(const StateSpace& plant, const StateSpace& controller, double dt_s) {
  (void)closed_loop_matrix(plant, controller);  // the same size checks
  const Eigen::Index n = plant.A.rows(), nc = controller.A.rows();
  const DiscreteSystem p = zoh_discretize(plant.A, plant.B, dt_s);
  Eigen::MatrixXd M(n + nc, n + nc);
  M.topLeftCorner(n, n) = p.Ad + p.Bd * controller.D * plant.C;
  if (nc > 0) {
    M.topRightCorner(n, nc) = p.Bd * controller.C;
    M.bottomLeftCorner(nc, n) = controller.B * plant.C;
    M.bottomRightCorner(nc, nc) = controller.A;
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

Eigen::MatrixXd poles_re_im(const Eigen::VectorXcd& poles) {
  Eigen::MatrixXd m(poles.size(), 2);
  for (Eigen::Index i = 0; i < poles.size(); ++i) m.row(i) << poles(i).real(), poles(i).imag();
  return m;
}

Eigen::RowVectorXd sliding_surface(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::VectorXcd& poles) {
  const Eigen::Index n = A.rows();
  if (B.cols() != 1 || B.rows() != n || poles.size() != n - 1)
    throw DesignError("sliding_surface: need one input and n - 1 = " + std::to_string(n - 1) + " poles, got B " +
                      std::to_string(B.rows()) + "x" + std::to_string(B.cols()) + " and " +
                      std::to_string(poles.size()) + " poles");
  if (controllability_rank(A, B) < n) throw DesignError("sliding_surface: (A, B) is not controllable");
  Eigen::MatrixXd Wc(n, n);
  Eigen::MatrixXd col = B;
  for (Eigen::Index k = 0; k < n; ++k) {
    Wc.col(k) = col;
    col = A * col;
  }
  // P(A) = prod (A - p_i I); real because the poles come in conjugate pairs.
  Eigen::MatrixXcd P = Eigen::MatrixXcd::Identity(n, n);
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    P = P * (A.cast<std::complex<double>>() - poles(i) * Eigen::MatrixXcd::Identity(n, n));
  if (P.imag().norm() > 1e-9 * std::max(1.0, P.real().norm()))
    throw DesignError("sliding_surface: the sliding poles are not closed under conjugation (|Im P(A)| = " +
                      std::to_string(P.imag().norm()) + ")");
  Eigen::RowVectorXd en = Eigen::RowVectorXd::Zero(n);
  en(n - 1) = 1.0;
  const Eigen::RowVectorXd S = en * Wc.inverse() * P.real();
  return S;
}

bool is_symmetric_psd(const Eigen::MatrixXd& M, double rel_tol) {
  if (M.rows() != M.cols()) return false;
  if (!M.isApprox(M.transpose())) return false;
  // Written as !(min < -tol) so that the test reads exactly as the controllers' checks it replaced.
  return !(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff() <
           -rel_tol * M.norm());
}

Eigen::MatrixXd psd_sqrt(const Eigen::MatrixXd& M, double rel_floor) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (M + M.transpose()));
  const double floor = rel_floor * std::max(es.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::VectorXd ev = es.eigenvalues().unaryExpr([floor](double v) { return v > floor ? std::sqrt(v) : 0.0; });
  return es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace ipbench::control
