// KFMPC design (control layer) against independent facts: closed-form Laguerre polynomials, numerical
// convolution, Lyapunov-equation integrals, Hamiltonian-eigenvector Riccati solutions, the LQR limit (Wang's own
// check, with his two-input example), brute-force QP, and the structure of the augmented cart-pole model.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <random>

#include "control/hildreth.hpp"
#include "control/kfmpc.hpp"
#include "control/laguerre.hpp"
#include "control/linear_model.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"

using namespace ipbench::control;

namespace {

CartPoleParameters preset(const std::string& name) {
  CartPoleParameters p;
  if (name == "ctms") p.pole_inertia_kgm2 = 0.006;
  return p;
}

AugmentedModel cartpole_augmented(const std::string& name, const std::vector<std::string>& outputs) {
  const StateSpace s = analytic_cartpole(preset(name));
  return augment_plant(s.A, s.B, output_matrix(outputs), s.B, DisturbanceModel::stochastic);
}

Eigen::MatrixXd table3_Q(const AugmentedModel& a) { return 1000.0 * a.C.transpose() * a.C; }

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

/// Gauss-Legendre nodes and weights on [-1, 1] (Golub-Welsch: eigen-decomposition of the Jacobi matrix).
void gauss_legendre(int n, Eigen::VectorXd& x, Eigen::VectorXd& w) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) J(k, k - 1) = J(k - 1, k) = k / std::sqrt(4.0 * k * k - 1.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J);
  x = es.eigenvalues();
  w = 2.0 * es.eigenvectors().row(0).transpose().array().square();
}

/// Composite Gauss-Legendre integral of f over [a, b] (panels x 16 nodes).
template <typename F>
Eigen::MatrixXd integrate(F f, double a, double b, int panels) {
  Eigen::VectorXd x, w;
  gauss_legendre(16, x, w);
  Eigen::MatrixXd sum;
  const double hp = (b - a) / panels;
  for (int k = 0; k < panels; ++k)
    for (int i = 0; i < 16; ++i) {
      const double t = a + hp * (k + 0.5 * (x(i) + 1.0));
      const Eigen::MatrixXd v = 0.5 * hp * w(i) * f(t);
      if (sum.size() == 0) sum = v;
      else sum += v;
    }
  return sum;
}

/// The Laguerre functions in closed form, l_i(t) = sqrt(2p) e^{-pt} L_i(2pt), L_i the Laguerre polynomials.
Eigen::VectorXd laguerre_closed_form(double p, int N, double t) {
  Eigen::VectorXd l(N);
  const double x = 2.0 * p * t;
  for (int i = 0; i < N; ++i) {
    double sum = 0.0, binom = 1.0, fact = 1.0, xp = 1.0;
    for (int k = 0; k <= i; ++k) {
      if (k > 0) {
        binom *= static_cast<double>(i - k + 1) / k;
        fact *= k;
        xp *= x;
      }
      sum += (k % 2 ? -1.0 : 1.0) * binom * xp / fact;
    }
    l(i) = std::sqrt(2.0 * p) * std::exp(-p * t) * sum;
  }
  return l;
}

/// Stabilizing CARE solution from the stable eigenvectors of the Hamiltonian (no SLICOT).
Eigen::MatrixXd hamiltonian_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                 const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -B * R.inverse() * B.transpose(), -Q, -A.transpose();
  Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(H);
  Eigen::MatrixXcd V(2 * n, n);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    if (es.eigenvalues()(i).real() < 0.0) V.col(k++) = es.eigenvectors().col(i);
  EXPECT_EQ(k, n);
  return (V.bottomRows(n) * V.topRows(n).inverse()).real();
}

/// Orthonormal basis of {w}^perp for the left null space of [[A_m, B_m], [C_m, 0]] (SVD): where the plant's
/// augmented state lives. Independent of the Krylov staircase in the code under test.
Eigen::MatrixXd plant_subspace(const AugmentedModel& a) {
  const Eigen::Index n = a.A.rows(), n1 = a.plant_states, m = a.B.cols();
  Eigen::MatrixXd T(n, n1 + m);
  T << a.A.leftCols(n1), a.B;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(T, Eigen::ComputeFullU);
  int r = 0;
  while (r < svd.singularValues().size() && svd.singularValues()(r) > 1e-9 * svd.singularValues()(0)) ++r;
  return svd.matrixU().leftCols(r);
}

/// int_0^T F^T Qt F dt with F = e^{Z t}, from the Lyapunov equation Z^T X + X Z = F(T)^T Qt F(T) - Qt solved by
/// Kronecker products (Z must have no eigenvalue pair summing to zero). No quadrature.
Eigen::MatrixXd lyapunov_integral(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& Qt, double T) {
  const Eigen::Index k = Z.rows();
  const Eigen::MatrixXd FT = (Z * T).exp();
  const Eigen::MatrixXd rhs = FT.transpose() * Qt * FT - Qt;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(k, k);
  Eigen::MatrixXd L(k * k, k * k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < k; ++j) L.block(i * k, j * k, k, k) = I(i, j) * Z.transpose() + Z(j, i) * I;
  const Eigen::VectorXd x = L.fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), k * k));
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), k, k);
}

/// Independent K_mpc for one input: Omega and Psi from the Lyapunov integral of the block exponential, the weight
/// correction from a Hamiltonian CARE on the plant subspace.
Eigen::MatrixXd independent_kmpc(const AugmentedModel& a, const Eigen::MatrixXd& Q, double r, double p, int N,
                                 double Tp, double alpha) {
  const Eigen::Index n = a.A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Qd = Q;
  if (alpha != 0.0) {
    const Eigen::MatrixXd V = plant_subspace(a);
    const Eigen::MatrixXd Pr = hamiltonian_care(V.transpose() * a.A * V, V.transpose() * a.B, V.transpose() * Q * V,
                                                Eigen::MatrixXd::Constant(1, 1, r));
    Qd = Q + 2.0 * alpha * V * Pr * V.transpose();
  }
  Eigen::MatrixXd Ap = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i)
    for (int k = 0; k <= i; ++k) Ap(i, k) = i == k ? -p : -2.0 * p;
  const Eigen::VectorXd L0 = Eigen::VectorXd::Constant(N, std::sqrt(2.0 * p));
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + N, n + N);
  Z.topLeftCorner(n, n) = a.A - alpha * I;
  Z.topRightCorner(n, N) = a.B * L0.transpose();
  Z.bottomRightCorner(N, N) = Ap.transpose();
  Eigen::MatrixXd Qt = Eigen::MatrixXd::Zero(n + N, n + N);
  Qt.topLeftCorner(n, n) = Qd;
  const Eigen::MatrixXd X = lyapunov_integral(Z, Qt, Tp);
  const Eigen::MatrixXd Omega = X.bottomRightCorner(N, N) + r * Eigen::MatrixXd::Identity(N, N);
  const Eigen::MatrixXd Psi = X.bottomLeftCorner(N, n);
  return L0.transpose() * Omega.llt().solve(Psi);
}

LaguerreMpcOptions cartpole_mpc(const AugmentedModel& a, double p, int N, double Tp, double alpha) {
  LaguerreMpcOptions o;
  o.networks = {laguerre_network(p, N)};
  o.horizon_s = Tp;
  o.Q = table3_Q(a);
  o.R = Eigen::VectorXd::Ones(1);
  o.alpha = alpha;
  return o;
}

double alpha_of(const std::string& name) { return name == "ctms" ? 6.0 : 2.0; }

}  // namespace

TEST(Laguerre, GeneratorMatchesTheClosedFormFunctions) {
  for (const auto& [p, N] : std::vector<std::pair<double, int>>{{1.0, 4}, {6.0, 8}, {9.0, 12}}) {
    const LaguerreNetwork net = laguerre_network(p, N);
    for (double t : {0.0, 0.1, 0.5, 1.3, 4.0})
      EXPECT_LT((laguerre_functions(net, t) - laguerre_closed_form(p, N, t)).norm(), 1e-11 * std::sqrt(p)) << p << " " << t;
  }
}

TEST(Laguerre, FunctionsAreOrthonormalOnTheHalfLine) {
  for (const auto& [p, N] : std::vector<std::pair<double, int>>{{1.0, 4}, {6.0, 8}, {9.0, 12}}) {
    const LaguerreNetwork net = laguerre_network(p, N);
    // Algebraic proof: int L L^T = X solves A_p X + X A_p^T + L0 L0^T = 0, and X = I does.
    EXPECT_LT((net.Ap + net.Ap.transpose() + net.L0 * net.L0.transpose()).norm(), 1e-12 * p);
    // Numerical check with the closed form (e^{-2p t} is e^-120 at the end).
    const Eigen::MatrixXd G = integrate(
        [&](double t) {
          const Eigen::VectorXd l = laguerre_closed_form(p, N, t);
          return Eigen::MatrixXd(l * l.transpose());
        },
        0.0, 60.0 / p, 120);
    EXPECT_LT((G - Eigen::MatrixXd::Identity(N, N)).norm(), 1e-9) << p;
  }
}

TEST(LaguerrePrediction, RecursionAndBlockExponentialEqualTheConvolutionIntegral) {
  for (const std::string pr : {"paper", "ctms"})
    for (double alpha : {0.0, alpha_of(pr)})
      for (const auto& [p, N] : std::vector<std::pair<double, int>>{{3.0, 4}, {9.0, 6}}) {
        const AugmentedModel a = cartpole_augmented(pr, {"x", "theta"});
        const Eigen::Index n = a.A.rows();
        const Eigen::MatrixXd Ad = a.A - alpha * Eigen::MatrixXd::Identity(n, n);
        const LaguerreNetwork net = laguerre_network(p, N);
        const LaguerrePrediction pred(Ad, a.B, {net});
        Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + N, n + N);
        Z.topLeftCorner(n, n) = Ad;
        Z.topRightCorner(n, N) = a.B * net.L0.transpose();
        Z.bottomRightCorner(N, N) = net.Ap.transpose();
        for (double t : {0.05, 0.3, 1.0, 2.0}) {
          const Eigen::MatrixXd conv = integrate(
              [&](double s) {
                return Eigen::MatrixXd(Eigen::MatrixXd((Ad * (t - s)).exp()) * a.B *
                                       laguerre_closed_form(p, N, s).transpose());
              },
              0.0, t, 20);
          SCOPED_TRACE(pr + " alpha " + std::to_string(alpha) + " p " + std::to_string(p) + " t " + std::to_string(t));
          EXPECT_LT(rel(pred.at(t), conv), 1e-9);
          EXPECT_LT(rel(Eigen::MatrixXd(Eigen::MatrixXd((Z * t).exp()).topRightCorner(n, N)), conv), 1e-10);
        }
      }
}

TEST(LaguerrePrediction, RecursionNeedsAPlusPInvertible) {
  // ctms with alpha = 6 = p: A - alpha I + p I = A, singular (the cart position mode at 0).
  const AugmentedModel a = cartpole_augmented("ctms", {"x", "theta"});
  EXPECT_THROW(LaguerrePrediction(a.A - 6.0 * Eigen::MatrixXd::Identity(6, 6), a.B, {laguerre_network(6.0, 4)}),
               DesignError);
  LaguerreMpcOptions o = cartpole_mpc(a, 6.0, 4, 1.0, 6.0);
  o.prediction = PredictionMethod::recursion;
  EXPECT_THROW(design_laguerre_mpc(a.A, a.B, o), DesignError);
  // The default (block exponential) has no such restriction.
  o.prediction = PredictionMethod::exponential;
  const LaguerreMpcDesign d = design_laguerre_mpc(a.A, a.B, o);
  EXPECT_FALSE(d.eq30_applicable);
  EXPECT_TRUE(d.K.allFinite());
}

TEST(LaguerreMpc, BothPredictionMethodsGiveTheSameGain) {
  for (const std::string pr : {"paper", "ctms"}) {
    const AugmentedModel a = cartpole_augmented(pr, {"x", "theta"});
    LaguerreMpcOptions o = cartpole_mpc(a, 9.0, 8, 2.0, alpha_of(pr));
    const LaguerreMpcDesign e = design_laguerre_mpc(a.A, a.B, o);
    o.prediction = PredictionMethod::recursion;
    const LaguerreMpcDesign r = design_laguerre_mpc(a.A, a.B, o);
    EXPECT_LT(rel(r.K, e.K), 1e-6) << pr;
    EXPECT_LT(e.eq30_discrepancy, 1e-6) << pr;
    EXPECT_GE(e.eq30_amplification, 1.0);
  }
}

TEST(LaguerreMpc, OmegaAndPsiMatchTheLyapunovIntegralsWithinTheReportedError) {
  for (const std::string pr : {"paper", "ctms"})
    for (const auto& [p, N, Tp] : std::vector<std::tuple<double, int, double>>{{6.0, 8, 2.0}, {9.0, 10, 3.0}}) {
      const AugmentedModel a = cartpole_augmented(pr, {"x", "theta"});
      const double alpha = alpha_of(pr);
      const LaguerreMpcDesign d = design_laguerre_mpc(a.A, a.B, cartpole_mpc(a, p, N, Tp, alpha));
      const Eigen::Index n = a.A.rows();
      const LaguerreNetwork net = laguerre_network(p, N);
      Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + N, n + N);
      Z.topLeftCorner(n, n) = d.A_design;
      Z.topRightCorner(n, N) = a.B * net.L0.transpose();
      Z.bottomRightCorner(N, N) = net.Ap.transpose();
      Eigen::MatrixXd Qt = Eigen::MatrixXd::Zero(n + N, n + N);
      Qt.topLeftCorner(n, n) = d.Q_design;
      const Eigen::MatrixXd X = lyapunov_integral(Z, Qt, Tp);
      const Eigen::MatrixXd Omega = X.bottomRightCorner(N, N) + Eigen::MatrixXd::Identity(N, N);
      const Eigen::MatrixXd Psi = X.bottomLeftCorner(N, n);
      SCOPED_TRACE(pr + " N " + std::to_string(N));
      EXPECT_LT(rel(d.Omega, Omega), 1e-7);
      EXPECT_LT(rel(d.Psi, Psi), 1e-7);
      const Eigen::MatrixXd K = net.L0.transpose() * Omega.llt().solve(Psi);
      const double err = rel(d.K, K);
      EXPECT_LT(err, 5e-6);
      // The step-halving estimate is honest: the true error is not far above it.
      EXPECT_LT(err, 10.0 * d.quadrature_error_K + 1e-10);
      EXPECT_LT(d.quadrature_error_K, 1e-6);
    }
}

TEST(LaguerreMpc, UnweightedGainMatchesGaussLegendreQuadrature) {
  // Without weighting Z has zero eigenvalues, so the Lyapunov route is singular: check against composite
  // Gauss-Legendre with e^{Z t} computed afresh at every node instead.
  for (const std::string pr : {"paper", "ctms"}) {
    const AugmentedModel a = cartpole_augmented(pr, {"x"});
    const double p = 6.0, Tp = 1.0;
    const int N = 6;
    const LaguerreMpcDesign d = design_laguerre_mpc(a.A, a.B, cartpole_mpc(a, p, N, Tp, 0.0));
    const Eigen::Index n = a.A.rows();
    const LaguerreNetwork net = laguerre_network(p, N);
    Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + N, n + N);
    Z.topLeftCorner(n, n) = a.A;
    Z.topRightCorner(n, N) = a.B * net.L0.transpose();
    Z.bottomRightCorner(N, N) = net.Ap.transpose();
    const Eigen::MatrixXd Q = table3_Q(a);
    const Eigen::MatrixXd X = integrate(
        [&](double t) {
          const Eigen::MatrixXd F = (Z * t).exp();
          const Eigen::MatrixXd top = F.topRows(n);
          return Eigen::MatrixXd(top.transpose() * Q * top);
        },
        0.0, Tp, 40);
    const Eigen::MatrixXd Omega = X.bottomRightCorner(N, N) + Eigen::MatrixXd::Identity(N, N);
    const Eigen::MatrixXd K = net.L0.transpose() * Omega.llt().solve(Eigen::MatrixXd(X.bottomLeftCorner(N, n)));
    EXPECT_LT(rel(d.K, K), 1e-6) << pr;
  }
}

TEST(LaguerreMpc, TendsToTheLqrGainAsNAndTpGrow) {
  // y = x: the augmented model is controllable, so the limit is the ordinary LQR gain (SLICOT) of (A, B, Q1, R1).
  for (const std::string pr : {"paper", "ctms"}) {
    const AugmentedModel a = cartpole_augmented(pr, {"x"});
    const Eigen::MatrixXd K_lqr = design_lqr(a.A, a.B, table3_Q(a), Eigen::MatrixXd::Identity(1, 1)).K;
    double previous = 1.0;
    for (const auto& [N, Tp] : std::vector<std::pair<int, double>>{{4, 1.0}, {8, 2.0}, {16, 4.0}, {24, 6.0}}) {
      const LaguerreMpcDesign d = design_laguerre_mpc(a.A, a.B, cartpole_mpc(a, 6.0, N, Tp, alpha_of(pr)));
      const double gap = rel(d.K, K_lqr);
      EXPECT_LT(gap, previous * 1.01) << pr << " N " << N;
      previous = gap;
    }
    EXPECT_LT(previous, 0.01) << pr;  // the 1 %; measured 1e-7 or below
    EXPECT_LT(previous, 1e-5) << pr;
  }
}

TEST(LaguerreMpc, NotControllableModelTendsToLqrOnTheControllableSubspace) {
  // y = [x, theta]: one uncontrollable mode at 0, identically zero on the plant; compare K V with the LQR gain of
  // the reduced model (Hamiltonian eigenvectors, not SLICOT).
  for (const std::string pr : {"paper", "ctms"}) {
    const AugmentedModel a = cartpole_augmented(pr, {"x", "theta"});
    const Eigen::MatrixXd V = plant_subspace(a);
    ASSERT_EQ(V.cols(), 5);
    const Eigen::MatrixXd Pr = hamiltonian_care(V.transpose() * a.A * V, V.transpose() * a.B,
                                                V.transpose() * table3_Q(a) * V, Eigen::MatrixXd::Identity(1, 1));
    const Eigen::MatrixXd Kr = a.B.transpose() * V * Pr;
    const LaguerreMpcDesign d = design_laguerre_mpc(a.A, a.B, cartpole_mpc(a, 6.0, 24, 6.0, alpha_of(pr)));
    EXPECT_LT(rel(d.K * V, Kr), 1e-5) << pr;
  }
}

TEST(LaguerreMpc, WangsTwoInputExampleApproachesLqr) {
  // Wang 2009, ch. 6: A_m = [-1 0 0; 0 -3 0; 3 3 -5], B_m = [1 0; 0 1; 1 1], C_m = [1 0 0; 0 1 0], Q = C^T C,
  // R = 0.2 I, p = (1.5, 2), T_p = 10 s: per-input networks. With N = (4, 4) the book's gain is near LQR; with
  // N = (10, 10) it is within 0.1 %.
  Eigen::MatrixXd Am(3, 3), Bm(3, 2), Cm(2, 3);
  Am << -1, 0, 0, 0, -3, 0, 3, 3, -5;
  Bm << 1, 0, 0, 1, 1, 1;
  Cm << 1, 0, 0, 0, 1, 0;
  const AugmentedModel a = augment_plant(Am, Bm, Cm, Bm, DisturbanceModel::stochastic);
  const Eigen::MatrixXd Q = a.C.transpose() * a.C;
  const Eigen::MatrixXd K_lqr = design_lqr(a.A, a.B, Q, 0.2 * Eigen::MatrixXd::Identity(2, 2)).K;
  for (int N : {4, 10}) {
    LaguerreMpcOptions o;
    o.networks = {laguerre_network(1.5, N), laguerre_network(2.0, N)};
    o.horizon_s = 10.0;
    o.Q = Q;
    o.R = Eigen::VectorXd::Constant(2, 0.2);
    const LaguerreMpcDesign d = design_laguerre_mpc(a.A, a.B, o);
    ASSERT_EQ(d.K.rows(), 2);
    ASSERT_EQ(d.K.cols(), 5);
    EXPECT_LT(rel(d.K, K_lqr), N == 4 ? 0.1 : 1e-3) << N;
    EXPECT_LT(d.closed_loop_poles.real().maxCoeff(), 0.0);
  }
}

TEST(LaguerreMpc, WithoutWeightingLongHorizonsAreIllConditioned) {
  // The weak spot the weighting fixes (notes section 2): e^{A t} grows like e^{5.57 t} on ctms.
  const AugmentedModel a = cartpole_augmented("ctms", {"x", "theta"});
  const LaguerreMpcDesign plain = design_laguerre_mpc(a.A, a.B, cartpole_mpc(a, 9.0, 8, 3.0, 0.0));
  const LaguerreMpcDesign weighted = design_laguerre_mpc(a.A, a.B, cartpole_mpc(a, 9.0, 8, 3.0, 6.0));
  EXPECT_GT(plain.cond_Omega, 1e10);
  EXPECT_LT(weighted.cond_Omega, 1e4);
  // T_p = 4 s without weighting overflows Omega's positive definiteness: a design error, not a silent gain.
  EXPECT_THROW(design_laguerre_mpc(a.A, a.B, cartpole_mpc(a, 9.0, 8, 4.0, 0.0)), DesignError);
}

TEST(LaguerreMpc, PrescribedDegreeOfStability) {
  const AugmentedModel a = cartpole_augmented("ctms", {"x", "theta"});
  const Eigen::MatrixXd V = plant_subspace(a);
  for (double beta : {1.0, 3.0}) {
    LaguerreMpcOptions o = cartpole_mpc(a, 9.0, 16, 3.0, 6.0);
    o.beta = beta;
    const LaguerreMpcDesign d = design_laguerre_mpc(a.A, a.B, o);
    // The poles the plant sees (A - B K on the plant subspace) are left of -beta.
    const Eigen::VectorXcd poles = sorted_eigenvalues(V.transpose() * (a.A - a.B * d.K) * V);
    EXPECT_LT(poles.real().maxCoeff(), -beta) << beta;
  }
}

TEST(LaguerreMpc, ConstraintRowsIntegrateTheLaguerreFunctions) {
  const std::vector<LaguerreNetwork> nets = {laguerre_network(6.0, 5), laguerre_network(2.0, 3)};
  const double T = 0.01;
  const LaguerreConstraintRows c = laguerre_constraint_rows(nets, T, {0.0, 0.2, 0.5});
  ASSERT_EQ(c.rate.rows(), 6);
  ASSERT_EQ(c.rate.cols(), 8);
  for (int k = 0; k < 3; ++k) {
    const double tau = std::vector<double>{0.0, 0.2, 0.5}[k];
    for (int j = 0; j < 2; ++j) {
      const int off = j == 0 ? 0 : 5, N = nets[j].N;
      const Eigen::RowVectorXd rate = c.rate.block(2 * k + j, off, 1, N);
      EXPECT_LT((rate.transpose() - laguerre_closed_form(nets[j].p, N, tau)).norm(), 1e-12);
      const Eigen::VectorXd S = tau > 0 ? Eigen::VectorXd(integrate(
                                              [&](double s) { return Eigen::MatrixXd(laguerre_closed_form(nets[j].p, N, s)); },
                                              0.0, tau, 4))
                                        : Eigen::VectorXd::Zero(N);
      const Eigen::RowVectorXd amp = c.amplitude.block(2 * k + j, off, 1, N);
      EXPECT_LT((amp.transpose() - (T * nets[j].L0 + S)).norm(), 1e-12);
      // Rows of one input leave the other input's parameters alone.
      EXPECT_EQ(c.rate.block(2 * k + j, j == 0 ? 5 : 0, 1, j == 0 ? 3 : 5).norm(), 0.0);
    }
  }
}

TEST(LaguerrePreview, MatchesGaussLegendreOfTheTrackingCostAndReducesToTheRegulatorTarget) {
  for (const std::string pr : {"paper", "ctms"}) {
    const AugmentedModel a = cartpole_augmented(pr, {"x", "theta"});
    const LaguerreMpcOptions o = cartpole_mpc(a, 6.0, 8, 2.0, alpha_of(pr));
    const LaguerreMpcDesign d = design_laguerre_mpc(a.A, a.B, o);
    const Eigen::Index n = a.A.rows(), Nt = d.Omega.rows();
    Eigen::VectorXd e_x = Eigen::VectorXd::Zero(n);
    e_x(kStateSize) = 1.0;  // the cart-position output of x_a = [dx_m/dt; x; theta]
    ASSERT_LT((a.A * e_x).norm(), 1e-12);  // an equilibrium direction
    const double T = 0.01;
    const int samples = 201;  // covers T_p = 2 s
    const Eigen::MatrixXd G = laguerre_reference_preview(a.B, o, d, e_x, T, samples);
    // A constant preview is the regulator's target x_ref = e_x r: the columns sum to H e_x.
    EXPECT_LT(rel(G.rowwise().sum(), d.H * e_x), 1e-6) << pr;
    EXPECT_LT(rel(laguerre_reference_preview(a.B, o, d, e_x, T, 1), d.H * e_x), 1e-6) << pr;
    // Any other reference: Omega^-1 int_0^Tp phi(t) Q_design e^{-alpha t} e_x r(t) dt with r linear between the
    // samples, by Gauss-Legendre on each sample interval and e^{Z t} afresh at every node.
    Eigen::VectorXd r_s(samples);
    for (int k = 0; k < samples; ++k) r_s(k) = 0.1 * std::sin(1.3 * k * T) + 0.05 * (k * T) * (k * T) - 0.02;
    const LaguerreNetwork& net = o.networks.front();
    Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + Nt, n + Nt);
    Z.topLeftCorner(n, n) = a.A - o.alpha * Eigen::MatrixXd::Identity(n, n);
    Z.topRightCorner(n, Nt) = a.B * net.L0.transpose();
    Z.bottomRightCorner(Nt, Nt) = net.Ap.transpose();
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Nt);
    for (int k = 0; k + 1 < samples; ++k)
      rhs += integrate(
          [&](double t) {
            const double s1 = (t - k * T) / T;
            const double r = (1.0 - s1) * r_s(k) + s1 * r_s(k + 1);
            const Eigen::MatrixXd phiT = (Z * t).exp().topRightCorner(n, Nt);
            return Eigen::MatrixXd(phiT.transpose() * d.Q_design * e_x * (std::exp(-o.alpha * t) * r));
          },
          k * T, (k + 1) * T, 1);
    const Eigen::VectorXd expected = d.Omega.llt().solve(rhs);
    EXPECT_LT(rel(G * r_s, expected), 2e-7) << pr;  // Simpson, 8 panels per 10 ms: 5e-8 measured (ctms)
    EXPECT_THROW(laguerre_reference_preview(a.B, o, d, e_x, T, 0), DesignError);
    EXPECT_THROW(laguerre_reference_preview(a.B, o, d, Eigen::VectorXd::Zero(n + 1), T, 5), DesignError);
  }
}

TEST(AugmentedModel, StructureOfTheCartPole) {
  const StateSpace s = analytic_cartpole(preset("ctms"));
  const Eigen::MatrixXd W1 = Eigen::MatrixXd::Identity(5, 5), W2 = Eigen::MatrixXd::Identity(6, 6);
  {  // y = x: controllable and observable.
    const AugmentedModel a = cartpole_augmented("ctms", {"x"});
    const StructureReport r = analyse_structure(a, s.A, s.B, output_matrix({"x"}), W1);
    EXPECT_EQ(r.controllability_rank, 5);
    EXPECT_EQ(r.observability_rank, 5);
    EXPECT_EQ(r.uncontrollable_modes.size(), 0);
    EXPECT_TRUE(r.warnings.empty());
  }
  {  // y = [x, theta]: rank 5 of 6, mode at 0, identically zero on the plant.
    const AugmentedModel a = cartpole_augmented("ctms", {"x", "theta"});
    const StructureReport r = analyse_structure(a, s.A, s.B, output_matrix({"x", "theta"}), W2);
    EXPECT_EQ(r.controllability_rank, 5);
    EXPECT_EQ(r.observability_rank, 6);
    ASSERT_EQ(r.uncontrollable_modes.size(), 1);
    EXPECT_LT(std::abs(r.uncontrollable_modes(0)), 1e-9);
    EXPECT_LT(r.uncontrollable_plant_residual, 1e-12);
    EXPECT_EQ(r.plant_directions_lost, 0);
    EXPECT_EQ(r.consistent_dimension, 5);
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings[0].find("cannot be moved"), std::string::npos);
  }
  {  // y = theta: rank 4 of 5 (theta/u has a zero at 0), the cart position is lost, a mode is unobservable.
    const AugmentedModel a = cartpole_augmented("ctms", {"theta"});
    const StructureReport r = analyse_structure(a, s.A, s.B, output_matrix({"theta"}), W1);
    EXPECT_EQ(r.controllability_rank, 4);
    EXPECT_EQ(r.observability_rank, 4);
    EXPECT_EQ(r.plant_directions_lost, 1);
    EXPECT_GE(r.warnings.size(), 3u);
  }
}

TEST(Kfmpc, KalmanGainMatchesAnIndependentFareSolution) {
  for (const std::string pr : {"paper", "ctms"})
    for (const std::vector<std::string>& outputs : {std::vector<std::string>{"x"}, std::vector<std::string>{"x", "theta"}}) {
      const StateSpace s = analytic_cartpole(preset(pr));
      const Eigen::MatrixXd Cm = output_matrix(outputs);
      KfmpcOptions o;
      const AugmentedModel a = augment_plant(s.A, s.B, Cm, s.B, DisturbanceModel::stochastic);
      o.mpc = cartpole_mpc(a, 6.0, 8, 2.0, alpha_of(pr));
      o.Q2 = Eigen::MatrixXd::Constant(1, 1, 1e5);
      const int q = static_cast<int>(outputs.size());
      o.R2 = 0.0025 * Eigen::MatrixXd::Identity(q, q);
      const KfmpcDesign d = design_kfmpc(s.A, s.B, Cm, s.B, o);
      SCOPED_TRACE(pr + " q " + std::to_string(q));
      EXPECT_LT(d.fare_residual, 1e-9);
      // Independent: the dual Hamiltonian on the plant subspace (x only: the whole space).
      const Eigen::MatrixXd V = plant_subspace(a);
      const Eigen::MatrixXd As = V.transpose() * a.A * V, Cs = a.C * V, Gs = V.transpose() * a.G;
      const Eigen::MatrixXd Pi = hamiltonian_care(As.transpose(), Cs.transpose(), Gs * o.Q2 * Gs.transpose(), o.R2);
      const Eigen::MatrixXd Kf = V * Pi * Cs.transpose() * o.R2.inverse();
      EXPECT_LT(rel(d.Kf, Kf), 1e-6);
      // And the MPC gain against the Lyapunov-integral implementation: the issue asks for 1e-3.
      const Eigen::MatrixXd K = independent_kmpc(a, table3_Q(a), 1.0, 6.0, 8, 2.0, alpha_of(pr));
      EXPECT_LT(rel(d.mpc.K, K), 1e-5);
      EXPECT_LT(d.estimator_poles.real().maxCoeff(), 0.0);
    }
}

TEST(Kfmpc, PlantLoopPolesAreRegulatorAndEstimatorPolesOnThePlantSubspace) {
  for (const std::string pr : {"paper", "ctms"}) {
    const StateSpace s = analytic_cartpole(preset(pr));
    const Eigen::MatrixXd Cm = output_matrix({"x", "theta"});
    const AugmentedModel a = augment_plant(s.A, s.B, Cm, s.B, DisturbanceModel::stochastic);
    KfmpcOptions o;
    o.mpc = cartpole_mpc(a, 6.0, 8, 2.0, alpha_of(pr));
    o.Q2 = Eigen::MatrixXd::Constant(1, 1, 1e5);
    o.R2 = 0.0025 * Eigen::MatrixXd::Identity(2, 2);
    const KfmpcDesign d = design_kfmpc(s.A, s.B, Cm, s.B, o);
    ASSERT_EQ(d.plant_loop_poles.size(), 4 + 5 + 1);
    // Separation on the 5-dimensional plant subspace: eig(A - B K)|_S together with eig(A_s - K_s C_s).
    const Eigen::MatrixXd& S = d.S;
    Eigen::MatrixXd both = Eigen::MatrixXd::Zero(10, 10);
    both.topLeftCorner(5, 5) = S.transpose() * (a.A - a.B * d.mpc.K) * S;
    both.bottomRightCorner(5, 5) = S.transpose() * (a.A - d.Kf * a.C) * S;
    const Eigen::VectorXcd sep = sorted_eigenvalues(both);
    for (int i = 0; i < 10; ++i) EXPECT_LT(std::abs(d.plant_loop_poles(i) - sep(i)), 1e-6 * (1 + std::abs(sep(i)))) << i;
    EXPECT_LT(d.plant_loop_poles.real().maxCoeff(), 0.0);
    EXPECT_LT(d.sampled_spectral_radius, 1.0);
    // The uncontrollable mode of the augmented model is not a plant-loop pole.
    for (int i = 0; i < 10; ++i) EXPECT_GT(std::abs(d.plant_loop_poles(i)), 0.1);
  }
}

TEST(Kfmpc, SampledLoopTendsToTheContinuousLoop) {
  const StateSpace s = analytic_cartpole(preset("ctms"));
  const Eigen::MatrixXd Cm = output_matrix({"x", "theta"});
  const AugmentedModel a = augment_plant(s.A, s.B, Cm, s.B, DisturbanceModel::stochastic);
  KfmpcOptions o;
  o.mpc = cartpole_mpc(a, 6.0, 8, 2.0, 6.0);
  o.Q2 = Eigen::MatrixXd::Constant(1, 1, 1e5);
  o.R2 = 0.0025 * Eigen::MatrixXd::Identity(2, 2);
  o.control_period_s = 1e-4;
  const KfmpcDesign d = design_kfmpc(s.A, s.B, Cm, s.B, o);
  // Each continuous pole s has a sampled pole near e^{s T}.
  for (Eigen::Index i = 0; i < d.plant_loop_poles.size(); ++i) {
    const std::complex<double> z = std::exp(d.plant_loop_poles(i) * o.control_period_s);
    double nearest = 1e9;
    for (Eigen::Index k = 0; k < d.sampled_loop_poles.size(); ++k)
      nearest = std::min(nearest, std::abs(d.sampled_loop_poles(k) - z));
    EXPECT_LT(nearest, 0.05 * std::abs(d.plant_loop_poles(i)) * o.control_period_s) << d.plant_loop_poles(i);
  }
}

TEST(Kfmpc, ThetaOnlyIsDesignedWithItsImmovableModesNamed) {
  const StateSpace s = analytic_cartpole(preset("paper"));
  const Eigen::MatrixXd Cm = output_matrix({"theta"});
  const AugmentedModel a = augment_plant(s.A, s.B, Cm, s.B, DisturbanceModel::stochastic);
  KfmpcOptions o;
  o.mpc = cartpole_mpc(a, 6.0, 8, 2.0, 2.0);
  o.Q2 = Eigen::MatrixXd::Constant(1, 1, 1e5);
  o.R2 = 0.0025 * Eigen::MatrixXd::Identity(1, 1);
  const KfmpcDesign d = design_kfmpc(s.A, s.B, Cm, s.B, o);
  EXPECT_EQ(d.structure.plant_directions_lost, 1);
  bool named = false;
  for (const auto& w : d.warnings) named = named || w.find("cannot regulate") != std::string::npos;
  EXPECT_TRUE(named);
  // The cart position (and its coasting velocity) stay at s = 0 in the plant loop: not stable, and said so.
  EXPECT_GE(d.plant_loop_poles.real().maxCoeff(), -1e-9);
}

TEST(KfmpcErrors, ImpossibleDesignsThrowWithValues) {
  EXPECT_THROW(laguerre_network(0.0, 4), DesignError);
  EXPECT_THROW(laguerre_network(1.0, 0), DesignError);
  const StateSpace s = analytic_cartpole(preset("ctms"));
  const Eigen::MatrixXd Cm = output_matrix({"x", "theta"});
  const AugmentedModel a = augment_plant(s.A, s.B, Cm, s.B, DisturbanceModel::deterministic);
  EXPECT_EQ(a.G.cols(), 0);
  KfmpcOptions o;
  o.mpc = cartpole_mpc(a, 6.0, 8, 2.0, 6.0);
  o.disturbance = DisturbanceModel::deterministic;
  o.Q2 = Eigen::MatrixXd::Zero(0, 0);
  o.R2 = 0.0025 * Eigen::MatrixXd::Identity(2, 2);
  // Eq. 20 has no process noise: the FARE has no stabilizing solution until it is regularized.
  try {
    design_kfmpc(s.A, s.B, Cm, s.B, o);
    ADD_FAILURE() << "expected DesignError";
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("regularization"), std::string::npos) << e.what();
  }
  o.regularization = 1.0;
  EXPECT_NO_THROW(design_kfmpc(s.A, s.B, Cm, s.B, o));
  // Sizes are checked.
  LaguerreMpcOptions bad = cartpole_mpc(a, 6.0, 8, 2.0, 6.0);
  bad.networks.push_back(laguerre_network(1.0, 2));
  EXPECT_THROW(design_laguerre_mpc(a.A, a.B, bad), DesignError);
  bad = cartpole_mpc(a, 6.0, 8, -1.0, 6.0);
  EXPECT_THROW(design_laguerre_mpc(a.A, a.B, bad), DesignError);
}

namespace {
// The QP's optimum by enumerating every active set: the equality-constrained optimum of each, kept if it is
// feasible with multipliers >= 0, the cheapest of those. Empty when none is found.
Eigen::VectorXd brute_force_qp(const Eigen::MatrixXd& E, const Eigen::VectorXd& F, const Eigen::MatrixXd& M,
                               const Eigen::VectorXd& gamma) {
  const int n = static_cast<int>(E.rows()), m = static_cast<int>(M.rows());
  double best = 1e300;
  Eigen::VectorXd best_x;
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> act;
    for (int i = 0; i < m; ++i)
      if (mask & (1 << i)) act.push_back(i);
    const int k = static_cast<int>(act.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    K.topLeftCorner(n, n) = E;
    rhs.head(n) = -F;
    for (int a = 0; a < k; ++a) {
      K.block(0, n + a, n, 1) = M.row(act[a]).transpose();
      K.block(n + a, 0, 1, n) = M.row(act[a]);
      rhs(n + a) = gamma(act[a]);
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < n + k) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    if ((M * x - gamma).maxCoeff() > 1e-9 || (k > 0 && sol.tail(k).minCoeff() < -1e-9)) continue;
    const double J = 0.5 * x.dot(E * x) + F.dot(x);
    if (J < best) {
      best = J;
      best_x = x;
    }
  }
  return best_x;
}
}  // namespace

TEST(Hildreth, MatchesBruteForceActiveSetEnumeration) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 4, m = 5;
    Eigen::MatrixXd Rr(n, n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) Rr(i, k) = g(rng);
    const Eigen::MatrixXd E = Rr * Rr.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd F(n), gamma(m);
    Eigen::MatrixXd M(m, n);
    for (int i = 0; i < n; ++i) F(i) = 3.0 * g(rng);
    for (int i = 0; i < m; ++i) {
      gamma(i) = 0.2 + std::abs(g(rng));
      for (int k = 0; k < n; ++k) M(i, k) = g(rng);
    }
    const Eigen::VectorXd best_x = brute_force_qp(E, F, M, gamma);
    ASSERT_GT(best_x.size(), 0);
    HildrethQp<8, 8> qp;
    qp.setup(E, M);
    HildrethQp<8, 8>::VarVector eta = -E.llt().solve(F);
    HildrethQp<8, 8>::ConVector gam = gamma;
    const auto r = qp.solve(eta, gam, 5000, 1e-13);
    EXPECT_TRUE(r.converged) << trial;
    EXPECT_LT((Eigen::VectorXd(eta) - best_x).norm(), 1e-6 * (1 + best_x.norm())) << trial;
  }
}

TEST(Hildreth, WarmStartedSequenceReusesTheActiveSetAndStaysExact) {
  // A slowly drifting linear term, as in consecutive MPC samples: each solve must equal the brute-force optimum
  // whether it came from the reused active set, the violated-bound guess or Hildreth's sweeps.
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 4, m = 6;
  Eigen::MatrixXd Rr(n, n), M(m, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) Rr(i, k) = g(rng);
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < n; ++k) M(i, k) = g(rng);
  const Eigen::MatrixXd E = Rr * Rr.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd F0(n), dF(n), gamma(m);
  for (int i = 0; i < n; ++i) {
    F0(i) = 3.0 * g(rng);
    dF(i) = g(rng);
  }
  for (int i = 0; i < m; ++i) gamma(i) = 0.2 + std::abs(g(rng));
  HildrethQp<8, 8> qp;
  qp.setup(E, M);
  int reused = 0, swept = 0, constrained = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd F = F0 * std::cos(0.03 * k) + 2.0 * dF * std::sin(0.05 * k);
    const Eigen::VectorXd best_x = brute_force_qp(E, F, M, gamma);
    ASSERT_GT(best_x.size(), 0) << k;
    HildrethQp<8, 8>::VarVector eta = -E.llt().solve(F);
    HildrethQp<8, 8>::ConVector gam = gamma;
    const auto r = qp.solve(eta, gam, 5000, 1e-10);
    EXPECT_TRUE(r.converged) << k;
    EXPECT_LT((Eigen::VectorXd(eta) - best_x).norm(), 1e-8 * (1 + best_x.norm())) << k;
    EXPECT_LE((M * Eigen::VectorXd(eta) - gamma).maxCoeff(), 1e-9) << k;
    if (r.constrained) ++constrained;
    if (r.constrained && r.iterations == 0) ++reused;
    if (r.iterations > 0) ++swept;
  }
  // The sequence exercises every path: most constrained samples reuse a set, and some need sweeps.
  EXPECT_GT(constrained, 50);
  EXPECT_GT(reused, constrained / 2);
  EXPECT_GT(swept, 0);
}
