// H-infinity synthesis (SLICOT SB10FD with gamma iteration) and norm (SLICOT AB13DD) against facts computed
// without SLICOT: closed-form norms, a dense frequency sweep, the Doyle-Glover-Khargonekar-Francis (DGKF 1989)
// two-Riccati central controller from Hamiltonian eigenvectors, and the LQG limit as gamma grows.
#include "control/hinf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>

#include "control/linear_model.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"

using namespace ipbench::control;

namespace {

using cd = std::complex<double>;

CartPoleParameters preset(bool ctms) {
  CartPoleParameters p;
  if (ctms) p.pole_inertia_kgm2 = 0.006;
  return p;
}

/// The generalized plant of controllers/hinf: w = [d; n_x; n_theta], z = [Q^1/2 x; R^1/2 u], y = [x; theta] + V^1/2 n.
GeneralizedPlant cartpole_plant(bool ctms, double q = 1000.0, double r = 1.0, double w = 1.0, double v = 1e-4) {
  const StateSpace s = analytic_cartpole(preset(ctms));
  GeneralizedPlant P;
  P.A = s.A;
  P.B1 = Eigen::MatrixXd::Zero(4, 3);
  P.B1.col(0) = std::sqrt(w) * s.B;
  P.B2 = s.B;
  P.C1 = Eigen::MatrixXd::Zero(5, 4);
  P.C1(0, 0) = std::sqrt(q);
  P.C1(2, 2) = std::sqrt(q);
  P.D11 = Eigen::MatrixXd::Zero(5, 3);
  P.D12 = Eigen::MatrixXd::Zero(5, 1);
  P.D12(4, 0) = std::sqrt(r);
  P.C2 = Eigen::MatrixXd::Zero(2, 4);
  P.C2(0, 0) = 1.0;
  P.C2(1, 2) = 1.0;
  P.D21 = Eigen::MatrixXd::Zero(2, 3);
  P.D21(0, 1) = std::sqrt(v);
  P.D21(1, 2) = std::sqrt(v);
  P.D22 = Eigen::MatrixXd::Zero(2, 1);
  return P;
}

Eigen::MatrixXcd freq_response(const StateSpace& s, double w) {
  const Eigen::Index n = s.A.rows();
  const Eigen::MatrixXcd M = cd(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - s.A.cast<cd>();
  return s.C.cast<cd>() * M.partialPivLu().solve(s.B.cast<cd>()) + s.D.cast<cd>();
}

double sigma_max(const StateSpace& s, double w) {
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(freq_response(s, w)).singularValues()(0);
}

/// Peak gain by a log-spaced sweep over [1e-4, 1e4] rad/s, then golden-section refinement around the best point.
double sweep_norm(const StateSpace& s, double* at = nullptr) {
  const int N = 4000;
  double best = sigma_max(s, 0.0), best_w = 0.0;
  int best_i = -1;
  for (int i = 0; i <= N; ++i) {
    const double w = std::pow(10.0, -4.0 + 8.0 * i / N);
    const double g = sigma_max(s, w);
    if (g > best) best = g, best_w = w, best_i = i;
  }
  if (best_i >= 0) {
    double a = std::pow(10.0, -4.0 + 8.0 * (best_i - 1) / N), b = std::pow(10.0, -4.0 + 8.0 * (best_i + 1) / N);
    const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int k = 0; k < 100; ++k) {
      const double c = b - phi * (b - a), d = a + phi * (b - a);
      if (sigma_max(s, c) > sigma_max(s, d)) b = d;
      else a = c;
    }
    const double w = 0.5 * (a + b), g = sigma_max(s, w);
    if (g > best) best = g, best_w = w;
  }
  if (at) *at = best_w;
  return best;
}

/// Stabilizing solution of A^T X + X A + X S X + Q = 0 (S, Q symmetric) from the Hamiltonian's stable eigenvectors.
/// ok = false when the Hamiltonian has eigenvalues on the imaginary axis or X1 is singular.
Eigen::MatrixXd riccati_hamiltonian(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S, const Eigen::MatrixXd& Q,
                                    bool& ok) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, S, -Q, -A.transpose();
  const Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(H);
  Eigen::MatrixXcd V(2 * n, n);
  Eigen::Index k = 0;
  ok = true;
  const double scale = H.norm();
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const cd l = es.eigenvalues()(i);
    if (std::abs(l.real()) < 1e-9 * scale) ok = false;
    if (l.real() < 0.0 && k < n) V.col(k++) = es.eigenvectors().col(i);
  }
  if (k != n) {
    ok = false;
    return Eigen::MatrixXd::Zero(n, n);
  }
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(V.topRows(n));
  if (!lu.isInvertible()) {
    ok = false;
    return Eigen::MatrixXd::Zero(n, n);
  }
  const Eigen::MatrixXd X = (V.bottomRows(n) * lu.inverse()).real();
  return 0.5 * (X + X.transpose());
}

/// DGKF central controller for D11 = 0, D22 = 0, C1^T D12 = 0, B1 D21^T = 0 (our cart-pole plant), after
/// normalizing D12^T D12 and D21 D21^T to I. feasible: both Riccati solutions exist, are PSD and rho(XY) < gamma^2.
struct Dgkf {
  bool feasible = false;
  StateSpace K;
  double rho = 0.0;
};
Dgkf dgkf(const GeneralizedPlant& P, double gamma) {
  const Eigen::MatrixXd R = P.D12.transpose() * P.D12, V = P.D21 * P.D21.transpose();
  const Eigen::MatrixXd Rmh = Eigen::MatrixXd(R.llt().matrixL()).inverse().transpose();  // R^{-1/2} (R = L L^T)
  const Eigen::MatrixXd Vmh = Eigen::MatrixXd(V.llt().matrixL()).inverse();            // V^{-1/2} on the left
  const Eigen::MatrixXd B2 = P.B2 * Rmh, C2 = Vmh * P.C2;
  const double g2 = 1.0 / (gamma * gamma);
  bool okx = false, oky = false;
  const Eigen::MatrixXd X = riccati_hamiltonian(P.A, g2 * P.B1 * P.B1.transpose() - B2 * B2.transpose(),
                                                P.C1.transpose() * P.C1, okx);
  const Eigen::MatrixXd Y = riccati_hamiltonian(P.A.transpose(), g2 * P.C1.transpose() * P.C1 - C2.transpose() * C2,
                                                P.B1 * P.B1.transpose(), oky);
  Dgkf d;
  const auto psd = [](const Eigen::MatrixXd& M) {
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff() > -1e-9 * (1.0 + M.norm());
  };
  d.rho = spectral_radius(X * Y);
  d.feasible = okx && oky && psd(X) && psd(Y) && d.rho < gamma * gamma;
  const Eigen::Index n = P.A.rows();
  const Eigen::MatrixXd F = -B2.transpose() * X, L = -Y * C2.transpose();
  const Eigen::MatrixXd Z = (Eigen::MatrixXd::Identity(n, n) - g2 * Y * X).inverse();
  d.K.A = P.A + g2 * P.B1 * P.B1.transpose() * X + B2 * F + Z * L * C2;
  d.K.B = -Z * L * Vmh;
  d.K.C = Rmh * F;
  d.K.D = Eigen::MatrixXd::Zero(P.B2.cols(), P.C2.rows());
  return d;
}

double max_rel_response_diff(const StateSpace& a, const StateSpace& b) {
  double worst = 0.0;
  for (int i = 0; i <= 40; ++i) {
    const double w = std::pow(10.0, -3.0 + 6.0 * i / 40);
    const Eigen::MatrixXcd ga = freq_response(a, w), gb = freq_response(b, w);
    worst = std::max(worst, (ga - gb).norm() / std::max(1e-300, gb.norm()));
  }
  return worst;
}

StateSpace make_ss(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                   const Eigen::MatrixXd& D) {
  StateSpace s;
  s.A = A;
  s.B = B;
  s.C = C;
  s.D = D;
  return s;
}

}  // namespace

TEST(HinfNorm, FirstOrderLagClosedForm) {
  // 3 / (s + 2): peak 1.5 at w = 0.
  const HinfNorm h = hinf_norm(make_ss(Eigen::MatrixXd::Constant(1, 1, -2.0), Eigen::MatrixXd::Constant(1, 1, 3.0),
                                       Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Zero(1, 1)));
  EXPECT_TRUE(h.stable);
  EXPECT_NEAR(h.value, 1.5, 1.5e-9);
  EXPECT_NEAR(h.peak_frequency_rad_s, 0.0, 1e-6);
}

TEST(HinfNorm, ResonantSecondOrderClosedForm) {
  // wn^2 / (s^2 + 2 z wn s + wn^2): peak 1 / (2 z sqrt(1 - z^2)) at wn sqrt(1 - 2 z^2).
  for (double z : {0.05, 0.2, 0.5}) {
    const double wn = 7.0;
    Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
    A << 0, 1, -wn * wn, -2 * z * wn;
    B << 0, wn * wn;
    C << 1, 0;
    const HinfNorm h = hinf_norm(make_ss(A, B, C, Eigen::MatrixXd::Zero(1, 1)));
    EXPECT_NEAR(h.value, 1.0 / (2 * z * std::sqrt(1 - z * z)), 1e-8 * h.value) << z;
    EXPECT_NEAR(h.peak_frequency_rad_s, wn * std::sqrt(1 - 2 * z * z), 1e-4 * wn) << z;
  }
}

TEST(HinfNorm, FeedthroughAndMimoAgainstSweep) {
  Eigen::MatrixXd A(3, 3), B(3, 2), C(2, 3), D(2, 2);
  A << -1, 2, 0, -2, -1, 0, 0.5, 0, -3;
  B << 1, 0, 0, 1, 1, 1;
  C << 1, 0, 1, 0, 1, 0;
  D << 0.1, 0, 0, -0.2;
  const StateSpace s = make_ss(A, B, C, D);
  EXPECT_NEAR(hinf_norm(s).value, sweep_norm(s), 1e-7 * sweep_norm(s));
}

TEST(HinfNorm, UnstableSystemHasNoHinfNorm) {
  const HinfNorm h = hinf_norm(make_ss(Eigen::MatrixXd::Constant(1, 1, 0.5), Eigen::MatrixXd::Constant(1, 1, 1.0),
                                       Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Zero(1, 1)));
  EXPECT_FALSE(h.stable);
  EXPECT_TRUE(std::isinf(h.value));
}

TEST(HinfNorm, RejectsInconsistentSizes) {
  EXPECT_THROW(hinf_norm(make_ss(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(1, 2),
                                 Eigen::MatrixXd::Zero(1, 1))),
               DesignError);
}

TEST(LowerLft, StaticGainOnFirstOrderPlant) {
  // x' = -x + w + u, z = x, y = x; u = -k y: T_zw = 1 / (s + 1 + k).
  GeneralizedPlant P;
  P.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  P.B1 = P.B2 = P.C1 = P.C2 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  P.D11 = P.D12 = P.D21 = P.D22 = Eigen::MatrixXd::Zero(1, 1);
  const double k = 4.0;
  const StateSpace K = make_ss(Eigen::MatrixXd::Zero(0, 0), Eigen::MatrixXd::Zero(0, 1), Eigen::MatrixXd::Zero(1, 0),
                               Eigen::MatrixXd::Constant(1, 1, -k));
  const StateSpace cl = lower_lft(P, K);
  EXPECT_NEAR(cl.A(0, 0), -1.0 - k, 1e-15);
  EXPECT_NEAR(hinf_norm(cl).value, 1.0 / (1.0 + k), 1e-9);
}

TEST(HinfSynthesis, CentralControllerEqualsTheTwoRiccatiFormulas) {
  for (bool ctms : {false, true}) {
    const GeneralizedPlant P = cartpole_plant(ctms);
    const HinfDesign d = hinf_gamma_iteration(P, 0.1);
    for (double gamma : {d.controller.gamma, 2.0 * d.gamma_opt, 10.0 * d.gamma_opt}) {
      HinfController k;
      ASSERT_EQ(hinf_synthesize(P, gamma, k), HinfStatus::ok);
      const Dgkf ref = dgkf(P, gamma);
      ASSERT_TRUE(ref.feasible) << "DGKF says gamma = " << gamma << " is infeasible";
      EXPECT_LT(max_rel_response_diff(k.K, ref.K), 1e-6) << "ctms " << ctms << ", gamma " << gamma;
      // Both closed loops meet the bound.
      EXPECT_LE(hinf_norm(lower_lft(P, k.K)).value, gamma);
    }
  }
}

TEST(HinfSynthesis, GammaIterationBracketsTheOptimumIndependently) {
  for (bool ctms : {false, true}) {
    const GeneralizedPlant P = cartpole_plant(ctms);
    const HinfDesign d = hinf_gamma_iteration(P, 0.1, 1e-3);
    SCOPED_TRACE(ctms ? "ctms" : "paper");
    EXPECT_LE(d.gamma_opt / d.gamma_infeasible - 1.0, 1e-3 + 1e-12);
    EXPECT_NEAR(d.controller.gamma, 1.1 * d.gamma_opt, 1e-12 * d.gamma_opt);
    // DGKF (no SLICOT): the bracket's ends are infeasible and feasible.
    EXPECT_FALSE(dgkf(P, d.gamma_infeasible).feasible);
    EXPECT_TRUE(dgkf(P, d.gamma_opt).feasible);
    // No stabilizing controller beats gamma_opt, so the delivered one sits between the bracket and its gamma.
    EXPECT_GE(d.achieved_norm, d.gamma_infeasible);
    EXPECT_LE(d.achieved_norm, d.controller.gamma);
    const StateSpace cl = lower_lft(P, d.controller.K);
    EXPECT_LT(sorted_eigenvalues(cl.A).real().maxCoeff(), 0.0);
    EXPECT_NEAR(d.achieved_norm, sweep_norm(cl), 1e-6 * d.achieved_norm);
  }
}

TEST(HinfSynthesis, LargeGammaTendsToTheLqgController) {
  // As gamma -> inf the central controller becomes the LQG controller with Q = C1^T C1, R = D12^T D12, process noise
  // B1 B1^T, measurement noise D21 D21^T: u = -K x_hat, x_hat' = A x_hat + B u + L (y - C x_hat).
  for (bool ctms : {false, true}) {
    const GeneralizedPlant P = cartpole_plant(ctms);
    HinfController k;
    ASSERT_EQ(hinf_synthesize(P, 1e7, k), HinfStatus::ok);
    const LqrDesign lqr = design_lqr(P.A, P.B2, P.C1.transpose() * P.C1, P.D12.transpose() * P.D12);
    const KalmanDesign kf = design_kalman(P.A, P.B2, P.C2, Eigen::MatrixXd::Identity(1, 1), P.D21 * P.D21.transpose());
    const StateSpace lqg = make_ss(P.A - P.B2 * lqr.K - kf.L * P.C2, kf.L, -lqr.K, Eigen::MatrixXd::Zero(1, 2));
    EXPECT_LT(max_rel_response_diff(k.K, lqg), 1e-5) << (ctms ? "ctms" : "paper");
  }
}

TEST(HinfSynthesis, StructuralFailuresAreDesignErrors) {
  GeneralizedPlant P = cartpole_plant(false);
  P.D21(1, 2) = 0.0;  // theta measured without noise: D21 loses row rank
  EXPECT_THROW(hinf_gamma_iteration(P), DesignError);
  HinfController k;
  EXPECT_EQ(hinf_synthesize(P, 100.0, k), HinfStatus::structural);
  GeneralizedPlant Q = cartpole_plant(false);
  Q.D12.setZero();  // u not weighted
  EXPECT_THROW(hinf_gamma_iteration(Q), DesignError);
  GeneralizedPlant bad = cartpole_plant(false);
  bad.B1 = Eigen::MatrixXd::Zero(3, 3);
  EXPECT_THROW(hinf_gamma_iteration(bad), DesignError);
  EXPECT_THROW(hinf_synthesize(cartpole_plant(false), -1.0, k), DesignError);
  // gamma_max below the optimum: no feasible gamma.
  EXPECT_THROW(hinf_gamma_iteration(cartpole_plant(false), 0.1, 1e-3, 0.5, 1.0), DesignError);
}

TEST(HinfSynthesis, TooSmallGammaIsReportedNotFatal) {
  const GeneralizedPlant P = cartpole_plant(true);
  HinfController k;
  EXPECT_EQ(hinf_synthesize(P, 1e-3, k), HinfStatus::gamma_too_small);
}

TEST(DisturbanceToState, MatchesTheLoopWrittenByHand) {
  const StateSpace s = analytic_cartpole(preset(true));
  StateSpace plant = s;
  plant.C = output_matrix({"x", "theta"});
  plant.D = Eigen::MatrixXd::Zero(2, 1);
  const HinfDesign d = hinf_gamma_iteration(cartpole_plant(true), 0.1);
  const StateSpace T = disturbance_to_state(plant, d.controller.K, 2);
  // theta(s) / F(s) = e3^T (sI - A - B K(s) C)^-1 B, evaluated directly.
  for (double w : {0.1, 1.0, 6.0, 30.0}) {
    const cd jw(0.0, w);
    const Eigen::MatrixXcd Kjw = freq_response(d.controller.K, w);
    const Eigen::MatrixXcd M = jw * Eigen::MatrixXcd::Identity(4, 4) - s.A.cast<cd>() -
                               s.B.cast<cd>() * Kjw * plant.C.cast<cd>();
    const cd direct = M.partialPivLu().solve(s.B.cast<cd>())(2, 0);
    EXPECT_LT(std::abs(freq_response(T, w)(0, 0) - direct), 1e-9 * std::abs(direct)) << w;
  }
}

TEST(SampledLoop, StaticGainMatchesTheDiscretizedPlant) {
  const StateSpace s = analytic_cartpole(preset(true));
  const LqrDesign lqr = design_lqr(s.A, s.B, Eigen::Vector4d(1, 0, 1, 0).asDiagonal().toDenseMatrix(),
                                   Eigen::MatrixXd::Identity(1, 1));
  StateSpace plant = s;
  const StateSpace K = make_ss(Eigen::MatrixXd::Zero(0, 0), Eigen::MatrixXd::Zero(0, 4), Eigen::MatrixXd::Zero(1, 0),
                               -lqr.K);
  const DiscreteSystem d = zoh_discretize(s.A, s.B, 0.01);
  EXPECT_LT((sampled_closed_loop_matrix(plant, K, 0.01) - (d.Ad - d.Bd * lqr.K)).norm(), 1e-12);
  EXPECT_LT(spectral_radius(d.Ad - d.Bd * lqr.K), 1.0);
}
