#include "tools/tuning/sampled_lq.hpp"

#include <cmath>

#include "control/lti.hpp"

namespace ipbench::tuning {

Eigen::MatrixXd discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) K.block(i * n, j * n, n, n) -= A(i, j) * A;
  // vec is column-major: vec(A X A^T) = (A kron A) vec(X).
  const Eigen::VectorXd x = K.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(W.data(), n * n));
  Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return 0.5 * (X + X.transpose());
}

namespace {
struct Sampled {
  Eigen::MatrixXd Acl, Bv, Bf, Cu, Du;
};

Sampled sampled(const LqProblem& p, const DiscreteController& c) {
  const control::DiscreteSystem d = control::zoh_discretize(p.plant.A, p.plant.B, p.period_s);
  const Eigen::Index n = 4, nc = c.Ad.rows(), q = p.C.rows();
  Sampled s;
  s.Acl = Eigen::MatrixXd::Zero(n + nc, n + nc);
  s.Acl.topLeftCorner(n, n) = d.Ad + d.Bd * c.D * p.C;
  s.Bv = Eigen::MatrixXd::Zero(n + nc, q);
  s.Bv.topRows(n) = d.Bd * c.D;
  s.Bf = Eigen::MatrixXd::Zero(n + nc, 1);
  s.Bf.topRows(n) = d.Bd;
  s.Cu = Eigen::MatrixXd::Zero(1, n + nc);
  s.Cu.leftCols(n) = c.D * p.C;
  s.Du = c.D;
  if (nc > 0) {
    s.Acl.topRightCorner(n, nc) = d.Bd * c.C;
    s.Acl.bottomLeftCorner(nc, n) = c.Bd * p.C;
    s.Acl.bottomRightCorner(nc, nc) = c.Ad;
    s.Bv.bottomRows(nc) = c.Bd;
    s.Cu.rightCols(nc) = c.C;
  }
  return s;
}
}  // namespace

Eigen::MatrixXd sampled_closed_loop(const LqProblem& p, const DiscreteController& c) { return sampled(p, c).Acl; }

Eigen::MatrixXd stationary_covariance(const LqProblem& p, const DiscreteController& c) {
  const Sampled s = sampled(p, c);
  const Eigen::MatrixXd V = p.noise_std.array().square().matrix().asDiagonal();
  return discrete_lyapunov(s.Acl, s.Bv * V * s.Bv.transpose());
}

LqCost evaluate_lq(const LqProblem& p, const DiscreteController& c) {
  LqCost r;
  const Sampled s = sampled(p, c);
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(s.Acl, false).eigenvalues();
  r.spectral_radius = ev.cwiseAbs().maxCoeff();
  r.stable = r.spectral_radius < 1.0 - 1e-9;
  if (!r.stable) return r;
  const double T = p.period_s;
  const auto steps = static_cast<long>(std::llround(p.duration_s / T));
  const auto k0 = static_cast<long>(std::llround(p.pulse_start_s / T));
  const auto k1 = k0 + static_cast<long>(std::llround(p.pulse_duration_s / T));
  Eigen::VectorXd xi = Eigen::VectorXd::Zero(s.Acl.rows());
  double J = 0.0;
  for (long k = 0; k < steps; ++k) {
    const Eigen::Vector4d x = xi.head(4);
    const double u = (s.Cu * xi)(0);
    J += T * (x.dot(p.Q * x) + p.R * u * u);
    r.peak_theta_rad = std::max(r.peak_theta_rad, std::abs(x(2)));
    r.peak_x_m = std::max(r.peak_x_m, std::abs(x(0)));
    r.peak_u_N = std::max(r.peak_u_N, std::abs(u));
    const double F = p.bias_N + (k >= k0 && k < k1 ? p.pulse_N : 0.0);
    xi = s.Acl * xi + s.Bf * F;
    if (!xi.allFinite()) return r;
  }
  r.deterministic = J;
  const Eigen::MatrixXd V = p.noise_std.array().square().matrix().asDiagonal();
  const Eigen::MatrixXd Sigma = discrete_lyapunov(s.Acl, s.Bv * V * s.Bv.transpose());
  const double ex = (p.Q * Sigma.topLeftCorner(4, 4)).trace();
  const double eu2 = (s.Cu * Sigma * s.Cu.transpose())(0, 0) + (s.Du * V * s.Du.transpose())(0, 0);
  r.noise = p.duration_s * (ex + p.R * eu2);
  r.noise_theta_std_rad = std::sqrt(std::max(0.0, Sigma(2, 2)));
  r.noise_u_std_N = std::sqrt(std::max(0.0, eu2));
  for (double k : p.margin_gains) {
    DiscreteController scaled = c;
    scaled.C *= k;
    scaled.D *= k;
    const double rho = Eigen::EigenSolver<Eigen::MatrixXd>(sampled(p, scaled).Acl, false).eigenvalues().cwiseAbs().maxCoeff();
    r.margin_violation += std::max(0.0, rho - (1.0 - 1e-9));
  }
  r.total = r.deterministic + r.noise + p.margin_penalty * r.margin_violation;
  if (!std::isfinite(r.total)) r.total = std::numeric_limits<double>::infinity();
  return r;
}

}  // namespace ipbench::tuning
