#include "control/laguerre.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "control/lti.hpp"
#include "control/riccati.hpp"

namespace ipbench::control {
namespace {

std::string str(const Eigen::MatrixXd& M) {
  static const Eigen::IOFormat one_line(Eigen::FullPrecision, Eigen::DontAlignCols, ", ", "; ", "", "", "[", "]");
  std::ostringstream os;
  os << M.format(one_line);
  return os.str();
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string dims(const Eigen::MatrixXd& M) { return std::to_string(M.rows()) + "x" + std::to_string(M.cols()); }

/// Running composite-Simpson sums of the two integrands, kept by node class so that halving the step only
/// evaluates the new midpoints: S = h/3 (ends + 4 odd + 2 even interior).
struct SimpsonSums {
  Eigen::MatrixXd ends_O, odd_O, even_O, ends_P, odd_P, even_P;
  void init(Eigen::Index N, Eigen::Index n) {
    ends_O = odd_O = even_O = Eigen::MatrixXd::Zero(N, N);
    ends_P = odd_P = even_P = Eigen::MatrixXd::Zero(N, n);
  }
  Eigen::MatrixXd omega(double h) const { return h / 3.0 * (ends_O + 4.0 * odd_O + 2.0 * even_O); }
  Eigen::MatrixXd psi(double h) const { return h / 3.0 * (ends_P + 4.0 * odd_P + 2.0 * even_P); }
};

}  // namespace

LaguerreNetwork laguerre_network(double p, int N) {
  if (!(p > 0.0) || !std::isfinite(p))
    throw DesignError("laguerre_network: the scaling pole p = " + num(p) + " must be positive and finite");
  if (N < 1) throw DesignError("laguerre_network: N = " + std::to_string(N) + " must be at least 1");
  LaguerreNetwork net;
  net.p = p;
  net.N = N;
  net.Ap = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i) {
    net.Ap(i, i) = -p;
    for (int k = 0; k < i; ++k) net.Ap(i, k) = -2.0 * p;
  }
  net.L0 = Eigen::VectorXd::Constant(N, std::sqrt(2.0 * p));
  return net;
}

Eigen::VectorXd laguerre_functions(const LaguerreNetwork& net, double t_s) {
  return Eigen::MatrixXd((net.Ap * t_s).exp()) * net.L0;
}

Eigen::MatrixXd laguerre_initial_block(const std::vector<LaguerreNetwork>& nets) {
  int total = 0;
  for (const auto& n : nets) total += n.N;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nets.size()), total);
  int off = 0;
  for (size_t j = 0; j < nets.size(); ++j) {
    L.block(static_cast<Eigen::Index>(j), off, 1, nets[j].N) = nets[j].L0.transpose();
    off += nets[j].N;
  }
  return L;
}

LaguerrePrediction::LaguerrePrediction(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       std::vector<LaguerreNetwork> nets)
    : A_(A), B_(B), nets_(std::move(nets)) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || B.cols() != static_cast<Eigen::Index>(nets_.size()))
    throw DesignError("LaguerrePrediction: A is " + dims(A) + " and B " + dims(B) + " but there are " +
                      std::to_string(nets_.size()) + " Laguerre networks (one per column of B)");
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (const auto& net : nets_) {
    lu_.emplace_back(A + net.p * I);
    const double rc = lu_.back().rcond();
    min_rcond_ = std::min(min_rcond_, rc);
    // The recursion divides by A + p I: it fails when -p is an eigenvalue of A (with exponential weighting,
    // A is A - alpha I, so p = alpha fails for a plant with a pole at 0).
    if (!(rc > 1e-12))
      throw DesignError("LaguerrePrediction: A + p I is singular (reciprocal condition " + num(rc) + ") for p = " +
                        num(net.p) + ": -p is an eigenvalue of the design matrix A = " + str(A) +
                        "; choose another p (or another alpha)");
    total_ += net.N;
  }
}

void LaguerrePrediction::evaluate(const Eigen::MatrixXd& eAt, const std::vector<Eigen::VectorXd>& L_t,
                                  Eigen::MatrixXd& phiT) const {
  const Eigen::Index n = A_.rows();
  phiT.resize(n, total_);
  Eigen::VectorXd sum(n), rhs(n);
  int off = 0;
  for (size_t j = 0; j < nets_.size(); ++j) {
    const LaguerreNetwork& net = nets_[j];
    const Eigen::VectorXd b = B_.col(static_cast<Eigen::Index>(j));
    const Eigen::VectorXd eb = eAt * b;
    const double l0 = net.L0(0);  // all entries of L(0) are sqrt(2p)
    sum.setZero();
    for (int i = 0; i < net.N; ++i) {
      // Y(:,i) = -B_j L_j(t)_i + e^{At} B_j L_j(0)_i
      rhs = -b * L_t[j](i) + eb * l0 - 2.0 * net.p * sum;
      phiT.col(off + i) = lu_[j].solve(rhs);
      sum += phiT.col(off + i);
    }
    off += net.N;
  }
}

double LaguerrePrediction::amplification() const {
  // S_i = sum_{k<=i} X(:,k) obeys S_i = (A - p I)(A + p I)^-1 S_{i-1} + (A + p I)^-1 Y(:,i): errors grow by the
  // spectral radius of (A - p I)(A + p I)^-1 per order, which exceeds 1 for every stable eigenvalue of A.
  const Eigen::VectorXcd ev = sorted_eigenvalues(A_);
  double worst = 1.0;
  for (const auto& net : nets_) {
    double rho = 0.0;
    for (Eigen::Index i = 0; i < ev.size(); ++i) rho = std::max(rho, std::abs((ev(i) - net.p) / (ev(i) + net.p)));
    worst = std::max(worst, std::pow(std::max(rho, 1.0), net.N - 1));
  }
  return worst;
}

Eigen::MatrixXd LaguerrePrediction::at(double t_s) const {
  std::vector<Eigen::VectorXd> L;
  for (const auto& net : nets_) L.push_back(laguerre_functions(net, t_s));
  Eigen::MatrixXd phiT;
  evaluate(Eigen::MatrixXd((A_ * t_s).exp()), L, phiT);
  return phiT;
}

Eigen::MatrixXd controllable_subspace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rel_tol) {
  const Eigen::Index n = A.rows();
  const double tol = rel_tol * std::max({1.0, A.norm(), B.norm()});
  Eigen::MatrixXd V(n, 0);
  Eigen::MatrixXd Z = B;
  while (V.cols() < n && Z.cols() > 0) {
    // Twice-orthogonalized Krylov block (classical Gram-Schmidt loses orthogonality once otherwise).
    for (int pass = 0; pass < 2; ++pass)
      if (V.cols() > 0) Z -= V * (V.transpose() * Z);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Z, Eigen::ComputeThinU);
    Eigen::Index k = 0;
    while (k < svd.singularValues().size() && svd.singularValues()(k) > tol) ++k;
    k = std::min(k, n - V.cols());
    if (k == 0) break;
    const Eigen::MatrixXd fresh = svd.matrixU().leftCols(k);
    Eigen::MatrixXd W(n, V.cols() + k);
    W << V, fresh;
    V = W;
    Z = A * fresh;
  }
  return V;
}

Eigen::MatrixXd orthogonal_complement(const Eigen::MatrixXd& V) {
  const Eigen::Index n = V.rows(), r = V.cols();
  if (r == 0) return Eigen::MatrixXd::Identity(n, n);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(V);
  const Eigen::MatrixXd Qfull = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  return Qfull.rightCols(n - r);
}

ReducedCare solve_care_controllable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R) {
  ReducedCare rc;
  rc.V = controllable_subspace(A, B);
  if (rc.V.cols() == 0) throw DesignError("solve_care_controllable: B = " + str(B) + " controls nothing");
  const Eigen::MatrixXd W = orthogonal_complement(rc.V);
  rc.uncontrollable = W.cols() > 0 ? sorted_eigenvalues(W.transpose() * A * W) : Eigen::VectorXcd();
  Eigen::MatrixXd Ar = rc.V.transpose() * A * rc.V, Br = rc.V.transpose() * B;
  Eigen::MatrixXd Qr = rc.V.transpose() * Q * rc.V;
  Qr = 0.5 * (Qr + Qr.transpose());
  // Modes the cost does not see (unobservable from Q^1/2, an A-invariant subspace U) cost nothing: the optimal
  // solution vanishes on U and is the stabilizing solution of the part observable from Q (O = U's complement),
  // which is autonomous: O^T A U = 0. Without this a cost-free mode on the imaginary axis (y = theta: the coasting
  // cart) would make the Riccati equation unsolvable.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Qr);
  const double qfloor = 1e-12 * std::max(es.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::MatrixXd Qhalf = es.eigenvectors() *
                                es.eigenvalues().unaryExpr([qfloor](double v) { return v > qfloor ? std::sqrt(v) : 0.0; }).asDiagonal() *
                                es.eigenvectors().transpose();
  const Eigen::MatrixXd O = controllable_subspace(Ar.transpose(), Qhalf);
  if (O.cols() == 0) throw DesignError("solve_care_controllable: Q = " + str(Q) + " weights no controllable mode");
  Eigen::MatrixXd Qo = O.transpose() * Qr * O;
  Qo = 0.5 * (Qo + Qo.transpose());
  const CareSolution sol = solve_care(O.transpose() * Ar * O, O.transpose() * Br, Qo, R);
  rc.X = rc.V * O * sol.X * O.transpose() * rc.V.transpose();
  rc.X = 0.5 * (rc.X + rc.X.transpose());
  rc.residual = sol.residual;
  return rc;
}

namespace {
// phi(t)^T = int_0^t e^{A(t-s)} B L0_block e^{Abar^T s} ds is the top-right block of e^{Z t},
// Z = [[A, B L0_block], [0, Abar^T]], Abar = blkdiag(A_p,j) (Van Loan).
Eigen::MatrixXd prediction_generator(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& L0_block,
                                     const std::vector<LaguerreNetwork>& networks) {
  const Eigen::Index n = A.rows(), Nt = L0_block.cols();
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + Nt, n + Nt);
  Z.topLeftCorner(n, n) = A;
  Z.topRightCorner(n, Nt) = B * L0_block;
  Eigen::Index off = n;
  for (const auto& net : networks) {
    Z.block(off, off, net.N, net.N) = net.Ap.transpose();
    off += net.N;
  }
  return Z;
}
}  // namespace

Eigen::MatrixXd laguerre_reference_preview(const Eigen::MatrixXd& B, const LaguerreMpcOptions& o,
                                           const LaguerreMpcDesign& d, const Eigen::VectorXd& ref_direction,
                                           double T_s, int samples, int panels_per_sample) {
  const Eigen::Index n = d.A_design.rows(), Nt = d.L0_block.cols();
  if (B.rows() != n || B.cols() != d.L0_block.rows() || ref_direction.size() != n || d.Omega.rows() != Nt ||
      d.Q_design.rows() != n)
    throw DesignError("laguerre_reference_preview: B is " + dims(B) + ", ref_direction has " +
                      std::to_string(ref_direction.size()) + " entries, the design has n = " + std::to_string(n) +
                      " and " + std::to_string(Nt) + " Laguerre parameters");
  if (samples < 1 || !(T_s > 0.0) || !std::isfinite(T_s) || panels_per_sample < 2 || panels_per_sample % 2 != 0)
    throw DesignError("laguerre_reference_preview: samples = " + std::to_string(samples) + " (>= 1), T_s = " +
                      num(T_s) + " s (> 0) and panels_per_sample = " + std::to_string(panels_per_sample) +
                      " (even, >= 2)");
  const Eigen::MatrixXd Z = prediction_generator(d.A_design, B, d.L0_block, o.networks);
  // The target enters the weighted problem as e^{-alpha tau} x_r(tau); Q_design x_r is the same at every node.
  const Eigen::VectorXd q_ref = d.Q_design * ref_direction;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(Nt, samples);
  const double T = o.horizon_s;
  const double h = T_s / panels_per_sample;
  const Eigen::MatrixXd F_h = (Z * h).exp();
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(n + Nt, n + Nt);  // e^{Z tau} at the interval's start
  for (int j = 0; j * T_s < T - 1e-12 * T; ++j) {
    const double a = j * T_s, b = std::min((j + 1) * T_s, T);
    // The last interval may be shorter than T_s: its own node spacing, starting from e^{Z a}.
    const bool full = b - a > T_s * (1.0 - 1e-12);
    const double hj = full ? h : (b - a) / panels_per_sample;
    const Eigen::MatrixXd Fstep = full ? F_h : (Z * hj).exp();
    Eigen::MatrixXd Fn = F;
    for (int i = 0; i <= panels_per_sample; ++i) {
      const double tau = a + i * hj;
      const double w = (i == 0 || i == panels_per_sample ? 1.0 : (i % 2 ? 4.0 : 2.0)) * hj / 3.0;
      const Eigen::VectorXd v = Fn.topRightCorner(n, Nt).transpose() * q_ref * (std::exp(-o.alpha * tau) * w);
      if (j + 1 < samples) {  // r linear between samples j and j + 1
        const double s1 = (tau - a) / T_s;
        rhs.col(j) += (1.0 - s1) * v;
        rhs.col(j + 1) += s1 * v;
      } else {
        rhs.col(samples - 1) += v;  // held after the last sample
      }
      if (i < panels_per_sample) Fn = Fn * Fstep;
    }
    F = Fn;  // e^{Z b}
  }
  return d.Omega.llt().solve(rhs);
}

LaguerreMpcDesign design_laguerre_mpc(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const LaguerreMpcOptions& o) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (n == 0 || A.cols() != n || B.rows() != n || m == 0)
    throw DesignError("design_laguerre_mpc: A is " + dims(A) + " and B " + dims(B) + "; need A n x n, B n x m");
  if (static_cast<Eigen::Index>(o.networks.size()) != m || o.R.size() != m)
    throw DesignError("design_laguerre_mpc: " + std::to_string(m) + " inputs but " + std::to_string(o.networks.size()) +
                      " Laguerre networks and " + std::to_string(o.R.size()) + " input weights");
  if (o.Q.rows() != n || o.Q.cols() != n || !o.Q.allFinite() || (o.Q - o.Q.transpose()).norm() > 1e-10 * std::max(1.0, o.Q.norm()))
    throw DesignError("design_laguerre_mpc: Q must be a symmetric " + std::to_string(n) + "x" + std::to_string(n) +
                      " matrix, got " + dims(o.Q) + " " + str(o.Q));
  if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(o.Q).eigenvalues().minCoeff() < -1e-10 * std::max(1.0, o.Q.norm()))
    throw DesignError("design_laguerre_mpc: Q must be positive semi-definite, got " + str(o.Q));
  for (Eigen::Index j = 0; j < m; ++j)
    if (!(o.R(j) > 0.0) || !std::isfinite(o.R(j)))
      throw DesignError("design_laguerre_mpc: input weight r_" + std::to_string(j) + " = " + num(o.R(j)) +
                        " must be positive");
  if (!(o.horizon_s > 0.0) || !std::isfinite(o.horizon_s))
    throw DesignError("design_laguerre_mpc: the horizon T_p = " + num(o.horizon_s) + " s must be positive");
  if (!std::isfinite(o.alpha) || !std::isfinite(o.beta) || o.beta < 0.0)
    throw DesignError("design_laguerre_mpc: alpha = " + num(o.alpha) + " must be finite and beta = " + num(o.beta) +
                      " finite and >= 0");
  if (!(o.quadrature_tol > 0.0) || o.max_intervals < 8)
    throw DesignError("design_laguerre_mpc: quadrature_tol = " + num(o.quadrature_tol) +
                      " must be > 0 and max_intervals = " + std::to_string(o.max_intervals) + " at least 8");

  LaguerreMpcDesign d;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Rm = o.R.asDiagonal();
  d.Q_design = o.Q;
  const double shift = o.alpha + o.beta;
  // The LQR gain of (A + beta I) on the controllable subspace: the correction when weighting, and the limit the
  // design should approach in every case (reported, so a short horizon is visible).
  try {
    const ReducedCare rc = solve_care_controllable(A + o.beta * I, B, o.Q, Rm);
    d.K_lqr = Rm.inverse() * B.transpose() * rc.X;
    if (shift != 0.0 && o.correct_weight) {
      d.P = rc.X;
      d.Q_design = o.Q + 2.0 * shift * rc.X;
      d.Q_design = 0.5 * (d.Q_design + d.Q_design.transpose());
    }
  } catch (const DesignError& e) {
    if (shift != 0.0 && o.correct_weight)
      throw DesignError(std::string("design_laguerre_mpc: the weight correction Q + 2 (alpha + beta) P needs the "
                                    "Riccati solution of (A + beta I, B, Q, R), which failed: ") +
                        e.what());
    d.K_lqr.resize(0, 0);
  }
  d.A_design = A - o.alpha * I;

  const int Nt = [&] {
    int t = 0;
    for (const auto& net : o.networks) t += net.N;
    return t;
  }();
  d.L0_block = laguerre_initial_block(o.networks);
  Eigen::MatrixXd R_L = Eigen::MatrixXd::Zero(Nt, Nt);
  {
    int off = 0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const LaguerreNetwork& net = o.networks[static_cast<size_t>(j)];
      R_L.block(off, off, net.N, net.N) = o.R(j) * Eigen::MatrixXd::Identity(net.N, net.N);
      off += net.N;
    }
  }
  // The default way to evaluate phi(t)^T (prediction_generator): eq. 30's triangular recursion amplifies
  // rounding by up to |(lambda - p) / (lambda + p)| per Laguerre order (see prediction).
  const Eigen::MatrixXd Z = prediction_generator(d.A_design, B, d.L0_block, o.networks);
  std::optional<LaguerrePrediction> recursion;
  try {
    recursion.emplace(d.A_design, B, o.networks);
    d.min_rcond_A_plus_pI = recursion->min_rcond();
    d.eq30_amplification = recursion->amplification();
  } catch (const DesignError&) {
    if (o.prediction == PredictionMethod::recursion) throw;
    d.eq30_applicable = false;
    d.min_rcond_A_plus_pI = 0.0;
    d.eq30_amplification = std::numeric_limits<double>::infinity();
  }

  // First step from the fastest time scale of the integrand (Laguerre decay p, the spectral radius of the design
  // matrix); then halve until Richardson's estimate says K is accurate to quadrature_tol.
  double rate = 1.0;
  for (const auto& net : o.networks) rate = std::max(rate, net.p * std::sqrt(static_cast<double>(net.N)));
  rate = std::max(rate, sorted_eigenvalues(d.A_design).cwiseAbs().maxCoeff());
  int M = std::max(4, 2 * static_cast<int>(std::ceil(o.horizon_s * rate / 4.0)));
  M = std::min(M, o.max_intervals / 2);
  const double T = o.horizon_s;

  SimpsonSums sums;
  sums.init(Nt, n);
  Eigen::MatrixXd E(n, n), phiT(n, Nt), QphiT(n, Nt), next(n, Nt);
  std::vector<Eigen::VectorXd> L(o.networks.size());
  auto add_node = [&](Eigen::MatrixXd& acc_O, Eigen::MatrixXd& acc_P) {
    if (o.prediction == PredictionMethod::recursion) recursion->evaluate(E, L, phiT);
    QphiT.noalias() = d.Q_design * phiT;
    acc_O.noalias() += phiT.transpose() * QphiT;
    acc_P.noalias() += QphiT.transpose() * E;
  };
  // count nodes t0, t0 + dt, ..., added into the given sums. e^{At}, phi(t)^T and L(t) advance by the semigroup
  // property e^{Z (t + dt)} = e^{Z t} e^{Z dt}, so rounding errors grow only linearly with the node count.
  auto add_nodes = [&](int count, double t0, double dt, Eigen::MatrixXd& acc_O, Eigen::MatrixXd& acc_P) {
    const Eigen::MatrixXd F0 = (Z * t0).exp(), Fs = (Z * dt).exp();
    E = F0.topLeftCorner(n, n);
    phiT = F0.topRightCorner(n, Nt);
    const Eigen::MatrixXd Es = Fs.topLeftCorner(n, n), Phis = Fs.topRightCorner(n, Nt);
    const Eigen::MatrixXd Lams = Fs.bottomRightCorner(Nt, Nt);
    // L_j(t) only feed the recursion; the exponential method reads phi from the block product.
    const bool need_L = o.prediction == PredictionMethod::recursion;
    std::vector<Eigen::MatrixXd> Lstep(need_L ? o.networks.size() : 0);
    for (size_t j = 0; j < Lstep.size(); ++j) {
      L[j] = laguerre_functions(o.networks[j], t0);
      Lstep[j] = (o.networks[j].Ap * dt).exp();
    }
    for (int k = 0; k < count; ++k) {
      if (k > 0) {
        // [[E, Phi], [0, Lam]] (t + dt) = [[E, Phi], [0, Lam]] (t) [[Es, Phis], [0, Lams]]
        next.noalias() = E * Phis;
        next.noalias() += phiT * Lams;
        phiT.swap(next);
        E = E * Es;
        for (size_t j = 0; j < Lstep.size(); ++j) L[j] = Lstep[j] * L[j];
      }
      add_node(acc_O, acc_P);
    }
  };
  // Coarsest grid: ends, odd and even interior nodes of M intervals.
  double h = T / M;
  add_nodes(1, 0.0, h, sums.ends_O, sums.ends_P);
  add_nodes(1, T, h, sums.ends_O, sums.ends_P);
  add_nodes(M / 2, h, 2.0 * h, sums.odd_O, sums.odd_P);
  add_nodes(M / 2 - 1, 2.0 * h, 2.0 * h, sums.even_O, sums.even_P);

  auto gain = [&](const Eigen::MatrixXd& Om, const Eigen::MatrixXd& Ps, Eigen::MatrixXd* Hout) {
    Eigen::MatrixXd Omega = Om + R_L;
    Omega = 0.5 * (Omega + Omega.transpose());
    const Eigen::LLT<Eigen::MatrixXd> llt(Omega);
    if (llt.info() != Eigen::Success)
      throw DesignError("design_laguerre_mpc: Omega is not positive definite (T_p = " + num(T) + " s): " + str(Omega));
    Eigen::MatrixXd Hm = llt.solve(Ps);
    Eigen::MatrixXd K = d.L0_block * Hm;
    if (Hout) *Hout = std::move(Hm);
    return K;
  };
  auto rel = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return (a - b).norm() / std::max(a.norm(), 1e-300);
  };

  // Romberg's first two columns: Simpson S_h (error O(h^4)), then one Richardson step
  // B_h = S_h + (S_h - S_2h) / 15 (composite Boole, error O(h^6)), whose error is estimated by halving the step
  // once more: |B_h - B_2h| / 63. The integrand is analytic, so the estimates are in the asymptotic regime once
  // the step resolves the fastest Laguerre function.
  Eigen::MatrixXd S_O = sums.omega(h), S_P = sums.psi(h), B_O, B_P, K, Kprev;
  double err = std::numeric_limits<double>::infinity(), err_O = err, err_P = err;
  int level = 0;
  while (true) {
    // Halve the step: every old node becomes an even interior node, the midpoints are the new odd ones.
    sums.even_O += sums.odd_O;
    sums.even_P += sums.odd_P;
    sums.odd_O.setZero();
    sums.odd_P.setZero();
    M *= 2;
    h = T / M;
    add_nodes(M / 2, h, 2.0 * h, sums.odd_O, sums.odd_P);
    const Eigen::MatrixXd Sn_O = sums.omega(h), Sn_P = sums.psi(h);
    const Eigen::MatrixXd Bn_O = Sn_O + (Sn_O - S_O) / 15.0, Bn_P = Sn_P + (Sn_P - S_P) / 15.0;
    const Eigen::MatrixXd Kn = gain(Bn_O, Bn_P, nullptr);
    if (level > 0) {
      err = rel(Kn, K) / 63.0;
      err_O = rel(Bn_O, B_O) / 63.0;
      err_P = rel(Bn_P, B_P) / 63.0;
    }
    S_O = Sn_O;
    S_P = Sn_P;
    B_O = Bn_O;
    B_P = Bn_P;
    K = Kn;
    ++level;
    if ((level > 1 && err <= o.quadrature_tol) || 2 * M > o.max_intervals) break;
  }
  d.K = gain(B_O, B_P, &d.H);
  d.Omega = B_O + R_L;
  d.Omega = 0.5 * (d.Omega + d.Omega.transpose());
  d.Psi = B_P;
  d.quadrature_intervals = M;
  d.quadrature_step_s = h;
  d.quadrature_error_K = err;
  d.quadrature_error_Omega = err_O;
  d.quadrature_error_Psi = err_P;
  // Eq. 30's recursion against the block exponential at a few points of the horizon: the size of the weak spot.
  if (recursion) {
    d.eq30_discrepancy = 0.0;
    for (int k = 1; k <= 4; ++k) {
      const double t = T * k / 4.0;
      const Eigen::MatrixXd F = (Z * t).exp();
      const Eigen::MatrixXd exact = F.topRightCorner(n, Nt);
      d.eq30_discrepancy = std::max(d.eq30_discrepancy, (recursion->at(t) - exact).norm() / std::max(exact.norm(), 1e-300));
    }
  } else {
    d.eq30_discrepancy = std::numeric_limits<double>::infinity();
  }
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d.Omega).eigenvalues();
  d.cond_Omega = ev.maxCoeff() / ev.minCoeff();
  d.closed_loop_poles = sorted_eigenvalues(A - B * d.K);
  return d;
}

}  // namespace ipbench::control
