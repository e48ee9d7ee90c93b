#include "control/kfmpc.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <sstream>

#include "control/lti.hpp"

namespace ipbench::control {
namespace {

std::string str(const Eigen::MatrixXd& M, int precision = 6) {
  const Eigen::IOFormat one_line(precision, Eigen::DontAlignCols, ", ", "; ", "", "", "[", "]");
  std::ostringstream os;
  os << M.format(one_line);
  return os.str();
}

std::string str(const Eigen::VectorXcd& v) {
  std::ostringstream os;
  os.precision(6);
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    os << (i ? ", " : "") << v(i).real();
    if (v(i).imag() != 0.0) os << (v(i).imag() < 0 ? " - " : " + ") << std::abs(v(i).imag()) << "i";
  }
  os << "]";
  return os.str();
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string dims(const Eigen::MatrixXd& M) { return std::to_string(M.rows()) + "x" + std::to_string(M.cols()); }

// Rounding leaves eigenvalues of order eps ||W|| where W is singular; their square roots would look like noise
// reaching every mode, so the noise square roots here treat eigenvalues below 1e-12 max|eig| as 0.
constexpr double kNoiseSqrtFloor = 1e-12;

Eigen::VectorXcd modes_on(const Eigen::MatrixXd& A, const Eigen::MatrixXd& basis) {
  if (basis.cols() == 0) return Eigen::VectorXcd();
  return sorted_eigenvalues(basis.transpose() * A * basis);
}

/// Orthonormal basis of the column span of T (SVD, relative rank tolerance).
Eigen::MatrixXd consistent_basis(const Eigen::MatrixXd& T) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(T, Eigen::ComputeFullU);
  Eigen::Index r = 0;
  const auto& sv = svd.singularValues();
  while (r < sv.size() && sv(r) > 1e-9 * std::max(1.0, sv(0))) ++r;
  return svd.matrixU().leftCols(r);
}

bool on_imaginary_axis(const Eigen::VectorXcd& modes, double tol) {
  for (Eigen::Index i = 0; i < modes.size(); ++i)
    if (std::abs(modes(i).real()) <= tol) return true;
  return false;
}

}  // namespace

AugmentedModel augment_plant(const Eigen::MatrixXd& Am, const Eigen::MatrixXd& Bm, const Eigen::MatrixXd& Cm,
                             const Eigen::MatrixXd& Bd, DisturbanceModel form) {
  const Eigen::Index n1 = Am.rows(), m = Bm.cols(), q = Cm.rows();
  if (n1 == 0 || Am.cols() != n1 || Bm.rows() != n1 || m == 0 || Cm.cols() != n1 || q == 0 || Bd.rows() != n1)
    throw DesignError("augment_plant: A_m " + dims(Am) + ", B_m " + dims(Bm) + ", C_m " + dims(Cm) + ", B_d " +
                      dims(Bd) + " do not fit (need n1 x n1, n1 x m, q x n1, n1 x d)");
  const Eigen::Index n = n1 + q;
  AugmentedModel a;
  a.plant_states = static_cast<int>(n1);
  a.outputs = static_cast<int>(q);
  a.A = Eigen::MatrixXd::Zero(n, n);
  a.A.topLeftCorner(n1, n1) = Am;
  a.A.bottomLeftCorner(q, n1) = Cm;
  a.B = Eigen::MatrixXd::Zero(n, m);
  a.B.topRows(n1) = Bm;
  a.C = Eigen::MatrixXd::Zero(q, n);
  a.C.rightCols(q) = Eigen::MatrixXd::Identity(q, q);
  if (form == DisturbanceModel::stochastic) {
    a.G = Eigen::MatrixXd::Zero(n, Bd.cols());
    a.G.topRows(n1) = Bd;
  } else {
    a.G = Eigen::MatrixXd::Zero(n, 0);
  }
  return a;
}

StructureReport analyse_structure(const AugmentedModel& a, const Eigen::MatrixXd& Am, const Eigen::MatrixXd& Bm,
                                  const Eigen::MatrixXd& Cm, const Eigen::MatrixXd& W) {
  StructureReport s;
  const Eigen::Index n = a.A.rows(), n1 = Am.rows(), m = Bm.cols(), q = Cm.rows();
  s.states = static_cast<int>(n);

  const Eigen::MatrixXd Vc = controllable_subspace(a.A, a.B);
  s.controllability_rank = static_cast<int>(Vc.cols());
  s.uncontrollable_directions = orthogonal_complement(Vc);
  s.uncontrollable_modes = modes_on(a.A, s.uncontrollable_directions);
  // The map (x_m, u) -> x_a = [A_m x_m + B_m u; C_m x_m]: its left null space holds the quantities that are
  // identically zero on the plant, its null space the plant directions x_a cannot see.
  Eigen::MatrixXd T(n, n1 + m);
  T << Am, Bm, Cm, Eigen::MatrixXd::Zero(q, m);
  {
    Eigen::MatrixXd Tf = Eigen::MatrixXd::Zero(n, n1 + m + a.G.cols());
    Tf.leftCols(n1 + m) = T;
    Tf.rightCols(a.G.cols()) = a.G;
    s.consistent_dimension = static_cast<int>(consistent_basis(Tf).cols());
  }
  if (s.uncontrollable_directions.cols() > 0)
    s.uncontrollable_plant_residual = (s.uncontrollable_directions.transpose() * T).norm() / std::max(1.0, T.norm());
  {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(T);
    int rank = 0;
    for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i)
      if (svd.singularValues()(i) > 1e-9 * std::max(1.0, svd.singularValues()(0))) ++rank;
    s.plant_directions_lost = static_cast<int>(n1 + m) - rank;
  }

  const Eigen::MatrixXd Vo = controllable_subspace(a.A.transpose(), a.C.transpose());
  s.observability_rank = static_cast<int>(Vo.cols());
  s.unobservable_directions = orthogonal_complement(Vo);
  s.unobservable_modes = modes_on(a.A, s.unobservable_directions);

  const Eigen::MatrixXd Vn = controllable_subspace(a.A, psd_sqrt(W, kNoiseSqrtFloor));
  s.noise_controllability_rank = static_cast<int>(Vn.cols());
  s.noise_uncontrollable_modes = modes_on(a.A, orthogonal_complement(Vn));

  if (s.uncontrollable_modes.size() > 0) {
    std::string w = "augmented model: controllability rank " + std::to_string(s.controllability_rank) + " of " +
                    std::to_string(n) + "; mode(s) at s = " + str(s.uncontrollable_modes) +
                    " cannot be moved by any feedback of du/dt (direction(s) w = " +
                    str(Eigen::MatrixXd(s.uncontrollable_directions.transpose()), 4) + ")";
    if (s.uncontrollable_plant_residual < 1e-9)
      w += "; w^T x_a is identically zero on the plant (||w^T [[A_m, B_m], [C_m, 0]]|| = " +
           num(s.uncontrollable_plant_residual) +
           "), so the mode is an artefact of the augmentation and is not a pole of the plant loop, but the "
           "estimate can drift along it";
    else
      w += "; it is excited on the plant (||w^T [[A_m, B_m], [C_m, 0]]|| = " + num(s.uncontrollable_plant_residual) +
           ") and stays a pole of the closed loop";
    s.warnings.push_back(w);
  }
  if (s.unobservable_modes.size() > 0)
    s.warnings.push_back("augmented model: observability rank " + std::to_string(s.observability_rank) + " of " +
                         std::to_string(n) + "; mode(s) at s = " + str(s.unobservable_modes) +
                         " cannot be moved by the estimator gain and stay poles of A - K_f C");
  if (s.plant_directions_lost > 0)
    s.warnings.push_back("augmented model: " + std::to_string(s.plant_directions_lost) +
                         " direction(s) of the plant (x_m, u) do not appear in x_a = [dx_m/dt; y] (with y = theta "
                         "alone: the cart position); the controller cannot regulate them");
  return s;
}

ObservableKalman design_kalman_observable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& W,
                                          const Eigen::MatrixXd& R2) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd Vo = controllable_subspace(A.transpose(), C.transpose());
  ObservableKalman k;
  if (Vo.cols() == n) {
    const KalmanDesign kd = design_kalman(A, Eigen::MatrixXd::Identity(n, n), C, W, R2);
    k.K = kd.L;
    k.Pi = kd.fare.X;
    k.residual = kd.fare.residual;
    return k;
  }
  // In the coordinates x = Vo x_o + U x_u the observable part x_o' = Vo^T A Vo x_o + Vo^T w is autonomous (the
  // unobservable subspace U is A-invariant), so its filter is an ordinary one; x_u gets no correction.
  const Eigen::Index r = Vo.cols();
  Eigen::MatrixXd Wo = Vo.transpose() * W * Vo;
  Wo = 0.5 * (Wo + Wo.transpose());
  const KalmanDesign kd =
      design_kalman(Vo.transpose() * A * Vo, Eigen::MatrixXd::Identity(r, r), C * Vo, Wo, R2);
  k.K = Vo * kd.L;
  k.Pi = Vo * kd.fare.X * Vo.transpose();
  k.residual = kd.fare.residual;
  return k;
}

LaguerreConstraintRows laguerre_constraint_rows(const std::vector<LaguerreNetwork>& nets, double period_s,
                                                const std::vector<double>& points_s, double alpha) {
  const Eigen::Index m = static_cast<Eigen::Index>(nets.size());
  int total = 0;
  for (const auto& n : nets) total += n.N;
  const Eigen::Index rows = static_cast<Eigen::Index>(points_s.size()) * m;
  LaguerreConstraintRows c{Eigen::MatrixXd::Zero(rows, total), Eigen::MatrixXd::Zero(rows, total)};
  for (size_t k = 0; k < points_s.size(); ++k) {
    const double tau = points_s[k];
    if (!(tau >= 0.0) || !std::isfinite(tau))
      throw DesignError("laguerre_constraint_rows: constraint time " + num(tau) + " s must be >= 0");
    int off = 0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const LaguerreNetwork& net = nets[static_cast<size_t>(j)];
      const Eigen::Index row = static_cast<Eigen::Index>(k) * m + j;
      // [e^{(A_p + alpha I) tau} L(0); int_0^tau e^{(A_p + alpha I) s} L(0) ds] from one block exponential, which
      // stays valid when A_p + alpha I is singular (alpha = p).
      const int N = net.N;
      Eigen::MatrixXd Zb = Eigen::MatrixXd::Zero(N + 1, N + 1);
      Zb.topLeftCorner(N, N) = net.Ap + alpha * Eigen::MatrixXd::Identity(N, N);
      Zb.topRightCorner(N, 1) = net.L0;
      const Eigen::MatrixXd F = (Zb * tau).exp();
      const Eigen::VectorXd Lt = F.topLeftCorner(N, N) * net.L0;
      const Eigen::VectorXd S = F.topRightCorner(N, 1);
      c.rate.block(row, off, 1, net.N) = Lt.transpose();
      c.amplitude.block(row, off, 1, net.N) = (period_s * net.L0 + S).transpose();
      off += net.N;
    }
  }
  return c;
}

KfmpcDesign design_kfmpc(const Eigen::MatrixXd& Am, const Eigen::MatrixXd& Bm, const Eigen::MatrixXd& Cm,
                         const Eigen::MatrixXd& Bd, const KfmpcOptions& o) {
  KfmpcDesign d;
  d.model = augment_plant(Am, Bm, Cm, Bd, o.disturbance);
  const AugmentedModel& a = d.model;
  const Eigen::Index n = a.A.rows(), q = a.C.rows(), m = a.B.cols(), n1 = Am.rows();
  if (o.Q2.rows() != a.G.cols() || o.Q2.cols() != a.G.cols())
    throw DesignError("design_kfmpc: Q2 is " + dims(o.Q2) + " but G has " + std::to_string(a.G.cols()) +
                      " column(s) (one per disturbance; 0 in the deterministic form)");
  if (o.R2.rows() != q || o.R2.cols() != q)
    throw DesignError("design_kfmpc: R2 is " + dims(o.R2) + " but there are " + std::to_string(q) + " outputs");
  if (!(o.regularization >= 0.0) || !std::isfinite(o.regularization))
    throw DesignError("design_kfmpc: regularization = " + num(o.regularization) + " must be >= 0");
  if (!(o.control_period_s > 0.0))
    throw DesignError("design_kfmpc: control period " + num(o.control_period_s) + " s must be positive");

  // The plant-consistent subspace S: the true x_a = [A_m x_m + B_m u + B_d F; C_m x_m] always lies in it.
  {
    Eigen::MatrixXd Tf = Eigen::MatrixXd::Zero(n, n1 + m + a.G.cols());
    Tf.leftCols(n1) = a.A.leftCols(n1);  // [A_m; C_m]
    Tf.middleCols(n1, m) = a.B;
    Tf.rightCols(a.G.cols()) = a.G;
    d.S = consistent_basis(Tf);
  }
  const Eigen::MatrixXd& Sb = d.S;
  const Eigen::Index ns = Sb.cols();
  d.process_noise = a.G * o.Q2 * a.G.transpose() + o.regularization * Sb * Sb.transpose();
  d.process_noise = 0.5 * (d.process_noise + d.process_noise.transpose());
  d.structure = analyse_structure(a, Am, Bm, Cm, d.process_noise);
  d.warnings = d.structure.warnings;

  d.mpc = design_laguerre_mpc(a.A, a.B, o.mpc);
  const Eigen::MatrixXd& K = d.mpc.K;

  // Kalman filter (eqs. 35-36) on S: A S = S A_s, so x_s = S^T x_a is an autonomous model of what the plant can do.
  const Eigen::MatrixXd As = Sb.transpose() * a.A * Sb, Cs = a.C * Sb, Bs = Sb.transpose() * a.B;
  Eigen::MatrixXd Ws = Sb.transpose() * d.process_noise * Sb;
  Ws = 0.5 * (Ws + Ws.transpose());
  // Modes of S that the process noise never reaches keep their open-loop place in the filter (stable ones) or
  // are mirrored (unstable ones); on the imaginary axis the FARE has no stabilizing solution (error below).
  const Eigen::VectorXcd unreached =
      modes_on(As, orthogonal_complement(controllable_subspace(As, psd_sqrt(Ws, kNoiseSqrtFloor))));
  if (unreached.size() > 0)
    d.warnings.push_back("estimator: the process noise reaches no mode at s = " + str(unreached) +
                         " of the plant subspace S; the Kalman filter cannot speed it up");
  Eigen::MatrixXd Ks;
  try {
    const ObservableKalman kf = design_kalman_observable(As, Cs, Ws, o.R2);
    Ks = kf.K;
    d.Pi = Sb * kf.Pi * Sb.transpose();
  } catch (const DesignError& e) {
    std::string why = "design_kfmpc: the filter Riccati equation (eq. 36) has no stabilizing solution";
    if (on_imaginary_axis(unreached, 1e-8 * std::max(1.0, a.A.norm())))
      why += ": the process noise G Q2 G^T + eps S S^T (eps = " + num(o.regularization) + ") reaches no mode at s = " +
             str(unreached) + "; give estimator.regularization > 0";
    throw DesignError(why + " (" + e.what() + ")");
  }
  d.Kf = Sb * Ks;
  const Eigen::MatrixXd R2inv = o.R2.inverse();
  d.fare_residual = (a.A * d.Pi + d.Pi * a.A.transpose() + d.process_noise -
                     d.Pi * a.C.transpose() * R2inv * a.C * d.Pi)
                        .norm() /
                    std::max(1.0, d.process_noise.norm());

  d.augmented_loop_poles = sorted_eigenvalues(a.A - a.B * K);
  const Eigen::MatrixXd Af = As - Ks * Cs;
  d.estimator_poles = sorted_eigenvalues(Af);
  if (ns < n)
    d.warnings.push_back("the plant can produce only a " + std::to_string(ns) + "-dimensional subspace S of the " +
                         std::to_string(n) +
                         " augmented states; the Kalman filter runs on S (x_hat = S x_hat_s), so it has " +
                         std::to_string(ns) + " poles and cannot drift along what the plant never does");

  const Eigen::MatrixXd KS = K * Sb;
  StateSpace c;
  c.A = Eigen::MatrixXd::Zero(ns + m, ns + m);
  c.A.topLeftCorner(ns, ns) = As - Bs * KS - Ks * Cs;
  c.A.bottomLeftCorner(m, ns) = -KS;
  c.B = Eigen::MatrixXd::Zero(ns + m, q);
  c.B.topRows(ns) = Ks;
  c.C = Eigen::MatrixXd::Zero(m, ns + m);
  c.C.rightCols(m) = Eigen::MatrixXd::Identity(m, m);
  c.D = Eigen::MatrixXd::Zero(m, q);
  d.controller = c;
  StateSpace plant{Am, Bm, Cm, Eigen::MatrixXd::Zero(q, m)};
  d.plant_loop_poles = sorted_eigenvalues(closed_loop_matrix(plant, c));

  const double T = o.control_period_s;
  const DiscreteSystem f = zoh_discretize(Af, Ks, T);
  d.Phi_f = f.Ad;
  d.Gamma_f = f.Bd;
  const DiscreteSystem p = zoh_discretize(Am, Bm, T);
  // Sampled loop over [x_m; x_hat_s; u_prev]: u = u_prev - T K S x_hat_s, x_m+ = Ad x_m + Bd u,
  // x_hat_s+ = Phi_f (x_hat_s + B_s (u - u_prev)) + Gamma_f C_m x_m, u_prev+ = u.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n1 + ns + m, n1 + ns + m);
  L.block(0, 0, n1, n1) = p.Ad;
  L.block(0, n1, n1, ns) = -T * p.Bd * KS;
  L.block(0, n1 + ns, n1, m) = p.Bd;
  L.block(n1, 0, ns, n1) = d.Gamma_f * Cm;
  L.block(n1, n1, ns, ns) = d.Phi_f * (Eigen::MatrixXd::Identity(ns, ns) - T * Bs * KS);
  L.block(n1 + ns, n1, m, ns) = -T * KS;
  L.block(n1 + ns, n1 + ns, m, m) = Eigen::MatrixXd::Identity(m, m);
  d.sampled_loop_poles = sorted_eigenvalues(L);
  d.sampled_spectral_radius = d.sampled_loop_poles.cwiseAbs().maxCoeff();
  if (d.sampled_spectral_radius >= 1.0)
    d.warnings.push_back("the sampled loop at T = " + num(T) + " s is not asymptotically stable: spectral radius " +
                         num(d.sampled_spectral_radius));
  if (d.plant_loop_poles.real().maxCoeff() >= 0.0)
    d.warnings.push_back("the continuous plant loop has poles in the closed right half plane: " +
                         str(d.plant_loop_poles));
  return d;
}

}  // namespace ipbench::control
