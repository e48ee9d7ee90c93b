#include "control/riccati.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control/linear_model.hpp"
#include "presets.hpp"

using namespace ipbench::control;

namespace {

using ipbench::test::ctms;

Eigen::MatrixXd cartpole_q(double k) { return Eigen::Vector4d(1, 0, 1, 0).asDiagonal() * k; }

Eigen::MatrixXd one() { return Eigen::MatrixXd::Identity(1, 1); }

double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

/// Stabilizing CARE solution from the stable eigenvectors of the Hamiltonian, without SLICOT.
Eigen::MatrixXd hamiltonian_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                 const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd G = B * R.inverse() * B.transpose();
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(H);
  Eigen::MatrixXcd V(2 * n, n);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    if (es.eigenvalues()(i).real() < 0.0) V.col(k++) = es.eigenvectors().col(i);
  EXPECT_EQ(k, n) << "Hamiltonian must split n stable / n unstable";
  const Eigen::MatrixXcd X = V.bottomRows(n) * V.topRows(n).inverse();
  EXPECT_LT(X.imag().norm(), 1e-9 * X.real().norm());
  return X.real();
}

double max_real_part(const Eigen::VectorXcd& v) { return v.real().maxCoeff(); }

}  // namespace

TEST(Riccati, CartPoleCareResidualIsTiny) {
  for (const auto& p : {CartPoleParameters{}, ctms()}) {
    const StateSpace s = analytic_cartpole(p);
    for (double k : {0.01, 0.1, 1.0, 10.0, 100.0}) {
      const CareSolution c = solve_care(s.A, s.B, cartpole_q(k), one());
      SCOPED_TRACE("I = " + std::to_string(p.pole_inertia_kgm2) + ", k = " + std::to_string(k));
      EXPECT_LT(c.residual, 1e-10);
      EXPECT_NEAR(c.residual, care_residual(s.A, s.B, cartpole_q(k), one(), c.X) / std::max(1.0, cartpole_q(k).norm()),
                  1e-15);
      EXPECT_TRUE(c.X == c.X.transpose());
      EXPECT_GT(c.rcond, 0.0);
      EXPECT_LE(c.rcond, 1.0);
      ASSERT_EQ(c.closed_loop_poles.size(), 4);
      EXPECT_LT(max_real_part(c.closed_loop_poles), 0.0);
      // The stabilizing solution of an LQR problem is positive semidefinite.
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c.X).eigenvalues().minCoeff(), -1e-9 * c.X.norm());
    }
  }
}

TEST(Riccati, CartPoleHeavyWeightsResidualAtRoundingLevel) {
  // With Q = 1e4 diag(1,0,1,0) the paper preset has ||X|| ~ 1e6 and ||A - G X|| ~ 2e3: rounding X alone to
  // double leaves ||residual|| ~ eps ||X|| ||A - G X|| ~ 3e-11 ||Q||, so measure against that floor.
  for (const auto& p : {CartPoleParameters{}, ctms()}) {
    const StateSpace s = analytic_cartpole(p);
    const Eigen::MatrixXd Q = cartpole_q(1e4);
    const CareSolution c = solve_care(s.A, s.B, Q, one());
    const double floor = std::numeric_limits<double>::epsilon() * c.X.norm() *
                         (s.A - s.B * s.B.transpose() * c.X).norm();
    EXPECT_LT(care_residual(s.A, s.B, Q, one(), c.X), 100 * floor);
    EXPECT_LT(c.residual, 1e-9);
    EXPECT_LT(max_real_part(c.closed_loop_poles), 0.0);
  }
}

TEST(Riccati, CartPoleLqrMatchesHamiltonianEigenvectors) {
  for (const auto& p : {CartPoleParameters{}, ctms()}) {
    const StateSpace s = analytic_cartpole(p);
    for (double k : {0.1, 1.0, 100.0}) {
      const Eigen::MatrixXd Q = cartpole_q(k);
      const LqrDesign d = design_lqr(s.A, s.B, Q, one());
      const Eigen::MatrixXd X = hamiltonian_care(s.A, s.B, Q, one());
      SCOPED_TRACE("I = " + std::to_string(p.pole_inertia_kgm2) + ", k = " + std::to_string(k));
      EXPECT_LT(rel_diff(d.care.X, X), 1e-6);
      EXPECT_LT(rel_diff(d.K, s.B.transpose() * X), 1e-6);
    }
  }
}

TEST(Riccati, LqrMatchesHamiltonianForMultiInputWithCrossWeights) {
  Eigen::MatrixXd A(3, 3), B(3, 2), Q(3, 3), R(2, 2);
  A << 0.5, 1, 0, -1, 0.2, 2, 0, 0.3, -1;
  B << 1, 0, 0, 0.5, 0.2, 1;
  Q << 2, 0.5, 0, 0.5, 1, 0.1, 0, 0.1, 3;
  R << 2, 0.3, 0.3, 1;
  const LqrDesign d = design_lqr(A, B, Q, R);
  const Eigen::MatrixXd X = hamiltonian_care(A, B, Q, R);
  EXPECT_LT(rel_diff(d.K, R.inverse() * B.transpose() * X), 1e-6);
  EXPECT_LT(d.care.residual, 1e-10);
}

TEST(Riccati, DoubleIntegratorTextbookGain) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const LqrDesign d = design_lqr(A, B, Eigen::MatrixXd::Identity(2, 2), one());
  ASSERT_EQ(d.K.rows(), 1);
  ASSERT_EQ(d.K.cols(), 2);
  EXPECT_NEAR(d.K(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(d.K(0, 1), std::sqrt(3.0), 1e-12);
  Eigen::MatrixXd X(2, 2);
  X << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  EXPECT_LT((d.care.X - X).norm(), 1e-12);
  // Closed loop s^2 + sqrt(3) s + 1: poles -sqrt(3)/2 +/- j/2.
  EXPECT_NEAR(d.care.closed_loop_poles(0).real(), -std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(std::abs(d.care.closed_loop_poles(0).imag()), 0.5, 1e-12);
}

TEST(Riccati, ScalarClosedForm) {
  struct Case {
    double a, b, q, r;
  };
  for (const Case c : {Case{1, 1, 1, 1}, Case{-2, 0.5, 3, 0.1}, Case{5, 2, 0.01, 10}, Case{0, 1, 4, 1}}) {
    const Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, c.a), B = Eigen::MatrixXd::Constant(1, 1, c.b),
                          Q = Eigen::MatrixXd::Constant(1, 1, c.q), R = Eigen::MatrixXd::Constant(1, 1, c.r);
    const LqrDesign d = design_lqr(A, B, Q, R);
    // 2 a x - b^2 x^2 / r + q = 0, positive root.
    const double root = std::sqrt(c.a * c.a + c.b * c.b * c.q / c.r);
    const double x = c.r * (c.a + root) / (c.b * c.b);
    SCOPED_TRACE("a = " + std::to_string(c.a) + ", b = " + std::to_string(c.b));
    EXPECT_NEAR(d.care.X(0, 0), x, 1e-12 * std::max(1.0, x));
    EXPECT_NEAR(d.K(0, 0), c.b * x / c.r, 1e-12 * std::max(1.0, c.b * x / c.r));
    EXPECT_NEAR(d.care.closed_loop_poles(0).real(), -root, 1e-12 * root);
  }
}

TEST(Kalman, CartPoleFilterEquation) {
  for (const auto& p : {CartPoleParameters{}, ctms()}) {
    const StateSpace s = analytic_cartpole(p);
    const Eigen::MatrixXd C = output_matrix({"x", "theta"});
    const Eigen::MatrixXd Qw = Eigen::MatrixXd::Constant(1, 1, 0.5);
    Eigen::MatrixXd Rv(2, 2);
    Rv << 1e-4, 0, 0, 1e-5;
    const KalmanDesign k = design_kalman(s.A, s.B, C, Qw, Rv);
    ASSERT_EQ(k.L.rows(), 4);
    ASSERT_EQ(k.L.cols(), 2);
    const Eigen::MatrixXd& P = k.fare.X;
    const Eigen::MatrixXd W = s.B * Qw * s.B.transpose();
    const Eigen::MatrixXd fare = s.A * P + P * s.A.transpose() + W - P * C.transpose() * Rv.inverse() * C * P;
    EXPECT_LT(fare.norm() / std::max(1.0, W.norm()), 1e-10);
    EXPECT_LT(k.fare.residual, 1e-10);
    EXPECT_LT(rel_diff(k.L, P * C.transpose() * Rv.inverse()), 1e-12);
    const Eigen::VectorXcd est_poles = Eigen::EigenSolver<Eigen::MatrixXd>(s.A - k.L * C).eigenvalues();
    EXPECT_LT(max_real_part(est_poles), 0.0);
    ASSERT_EQ(k.fare.closed_loop_poles.size(), 4);
    for (Eigen::Index i = 0; i < 4; ++i)
      EXPECT_LT((est_poles.array() - k.fare.closed_loop_poles(i)).abs().minCoeff(), 1e-9 * est_poles.norm());
  }
}

TEST(Kalman, DualOfLqr) {
  const StateSpace s = analytic_cartpole(ctms());
  const Eigen::MatrixXd C = output_matrix({"x", "theta"});
  Eigen::MatrixXd G(4, 2), Qw(2, 2), Rv(2, 2);
  G << 0, 0, 1, 0, 0, 0.3, 0, 1;
  Qw << 2, 0.1, 0.1, 0.5;
  Rv << 0.01, 0.002, 0.002, 0.02;
  const KalmanDesign k = design_kalman(s.A, G, C, Qw, Rv);
  const LqrDesign dual = design_lqr(s.A.transpose(), C.transpose(), G * Qw * G.transpose(), Rv);
  EXPECT_LT(rel_diff(k.L, dual.K.transpose()), 1e-12);
  EXPECT_LT(rel_diff(k.fare.X, hamiltonian_care(s.A.transpose(), C.transpose(), G * Qw * G.transpose(), Rv)), 1e-6);
}

TEST(Kalman, ScalarClosedForm) {
  // p' = 2 a p + qw - p^2 / rv: p = rv (a + sqrt(a^2 + qw / rv)), L = p / rv.
  const double a = 0.7, qw = 2.0, rv = 0.3;
  const auto M = [](double v) { return Eigen::MatrixXd::Constant(1, 1, v); };
  const KalmanDesign k = design_kalman(M(a), M(1.0), M(1.0), M(qw), M(rv));
  const double p = rv * (a + std::sqrt(a * a + qw / rv));
  EXPECT_NEAR(k.fare.X(0, 0), p, 1e-12);
  EXPECT_NEAR(k.L(0, 0), p / rv, 1e-12);
  EXPECT_NEAR(k.fare.closed_loop_poles(0).real(), -std::sqrt(a * a + qw / rv), 1e-12);
}

TEST(RiccatiErrors, UnstabilizablePairThrows) {
  const StateSpace s = analytic_cartpole(ctms());
  EXPECT_THROW(solve_care(s.A, Eigen::MatrixXd::Zero(4, 1), cartpole_q(1.0), one()), DesignError);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(1, 1, 1.0);
  EXPECT_THROW(design_lqr(a, Eigen::MatrixXd::Zero(1, 1), one(), one()), DesignError);
  // The unstable mode 2 is not reachable from the input.
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << -1, 0, 0, 2;
  B << 1, 0;
  EXPECT_THROW(design_lqr(A, B, Eigen::MatrixXd::Identity(2, 2), one()), DesignError);
}

TEST(RiccatiErrors, UnobservableImaginaryAxisModeThrows) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  EXPECT_THROW(design_lqr(A, B, Eigen::MatrixXd::Zero(2, 2), one()), DesignError);
}

TEST(RiccatiErrors, NonPositiveRThrows) {
  const StateSpace s = analytic_cartpole({});
  EXPECT_THROW(design_lqr(s.A, s.B, cartpole_q(1.0), Eigen::MatrixXd::Zero(1, 1)), DesignError);
  EXPECT_THROW(design_lqr(s.A, s.B, cartpole_q(1.0), -one()), DesignError);
  Eigen::MatrixXd B2(4, 2), R2(2, 2);
  B2 << s.B, s.B;
  R2 << 1, 2, 2, 1;  // symmetric, eigenvalues 3 and -1
  EXPECT_THROW(design_lqr(s.A, B2, cartpole_q(1.0), R2), DesignError);
  R2 << 1, 0.5, 0, 1;  // not symmetric
  EXPECT_THROW(design_lqr(s.A, B2, cartpole_q(1.0), R2), DesignError);
  const Eigen::MatrixXd C = output_matrix({"x"});
  EXPECT_THROW(design_kalman(s.A, s.B, C, one(), -one()), DesignError);
}

TEST(RiccatiErrors, MessagePrintsTheValues) {
  try {
    design_lqr(Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Ones(1, 1), one(), -one() * 2.5);
    FAIL() << "expected DesignError";
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("-2.5"), std::string::npos) << e.what();
  }
}

TEST(RiccatiErrors, MismatchedSizesThrow) {
  const StateSpace s = analytic_cartpole({});
  const Eigen::MatrixXd Q = cartpole_q(1.0);
  EXPECT_THROW(design_lqr(s.A, s.B, Q, Eigen::MatrixXd::Identity(2, 2)), DesignError);
  EXPECT_THROW(design_lqr(s.A, Eigen::MatrixXd::Ones(3, 1), Q, one()), DesignError);
  EXPECT_THROW(design_lqr(s.A, s.B, Eigen::MatrixXd::Identity(3, 3), one()), DesignError);
  EXPECT_THROW(design_lqr(s.A.leftCols(3), s.B, Q, one()), DesignError);
  EXPECT_THROW(design_lqr(Eigen::MatrixXd(), Eigen::MatrixXd(), Eigen::MatrixXd(), Eigen::MatrixXd()), DesignError);
  const Eigen::MatrixXd C = output_matrix({"x", "theta"});
  EXPECT_THROW(design_kalman(s.A, s.B, C, one(), one()), DesignError);
  EXPECT_THROW(design_kalman(s.A, s.B, C.leftCols(3), one(), Eigen::MatrixXd::Identity(2, 2)), DesignError);
  EXPECT_THROW(design_kalman(s.A, s.B, C, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2)),
               DesignError);
  EXPECT_THROW(design_kalman(s.A, Eigen::MatrixXd::Ones(3, 1), C, one(), Eigen::MatrixXd::Identity(2, 2)),
               DesignError);
}

TEST(RiccatiErrors, AsymmetricQThrows) {
  const StateSpace s = analytic_cartpole({});
  Eigen::MatrixXd Q = cartpole_q(1.0);
  Q(0, 2) = 0.5;
  EXPECT_THROW(design_lqr(s.A, s.B, Q, one()), DesignError);
}

TEST(KalmanErrors, UndetectablePairThrows) {
  // Measuring only the velocities leaves the cart position (an open-loop integrator) unobservable.
  const StateSpace s = analytic_cartpole(ctms());
  const Eigen::MatrixXd C = output_matrix({"x_dot", "theta_dot"});
  EXPECT_THROW(design_kalman(s.A, s.B, C, one(), Eigen::MatrixXd::Identity(2, 2) * 1e-3), DesignError);
}
