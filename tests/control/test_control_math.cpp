// The shared control math of src/control/lti.hpp and linear_model.hpp that the controllers adapt: Ackermann's
// sliding surface, the PSD check, the PSD square root, poles as [re, im] rows and the measured plant.
#include <gtest/gtest.h>

#include <complex>
#include <stdexcept>

#include "control/linear_model.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "presets.hpp"

using namespace ipbench::control;

namespace {

using cd = std::complex<double>;

using ipbench::test::ctms;

/// Eigenvalues of the sliding motion x' = (I - B S) A x; besides the sliding poles it has 0 (the s direction).
Eigen::VectorXcd sliding_motion_poles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::RowVectorXd& S) {
  return sorted_eigenvalues((Eigen::MatrixXd::Identity(A.rows(), A.rows()) - B * S) * A);
}

}  // namespace

TEST(SlidingSurface, AckermannSurfacePlacesTheSlidingPoles) {
  // A generic controllable system: S B = 1 and the motion on S x = 0, x' = (I - B S) A x, has the given poles
  // (the extra eigenvalue 0 belongs to the s direction, which (I - B S) removes).
  Eigen::MatrixXd A(4, 4), B(4, 1);
  A << 0, 1, 0, 0, 0.3, -0.2, 2.0, 0.1, 0, 0, 0, 1, -0.5, 0.4, 7.0, 0.0;
  B << 0.2, 1.0, -0.3, 2.0;
  Eigen::VectorXcd poles(3);
  poles << std::complex<double>(-1, 2), std::complex<double>(-1, -2), -4.0;
  const Eigen::RowVectorXd S = sliding_surface(A, B, poles);
  EXPECT_NEAR((S * B)(0, 0), 1.0, 1e-12);
  const Eigen::VectorXcd ev = sliding_motion_poles(A, B, S);
  Eigen::VectorXcd want(4);
  want << -4.0, std::complex<double>(-1, -2), std::complex<double>(-1, 2), 0.0;
  for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(ev(i) - want(i)), 1e-9) << i;
  Eigen::VectorXcd bad(3);
  bad << std::complex<double>(-1, 2), -2.0, -4.0;
  EXPECT_THROW(sliding_surface(A, B, bad), DesignError);
}

TEST(SlidingSurface, CartPoleSurfaceHasUnitGainAndTheRequestedPoles) {
  // The two plant presets and the fsmc's default kind of poles (a complex pair and a real pole).
  for (const CartPoleParameters& p : {CartPoleParameters{}, ctms()}) {
    const StateSpace s = analytic_cartpole(p);
    Eigen::VectorXcd poles(3);
    poles << cd(-2.0, 1.5), cd(-2.0, -1.5), cd(-6.0, 0.0);
    const Eigen::RowVectorXd S = sliding_surface(s.A, s.B, poles);
    ASSERT_EQ(S.size(), 4);
    EXPECT_NEAR((S * s.B)(0, 0), 1.0, 1e-9);
    // On s = 0 with the equivalent control u = -S A x, the motion is (I - B S) A: the three poles and 0.
    const Eigen::VectorXcd ev = sliding_motion_poles(s.A, s.B, S);
    Eigen::VectorXcd want(4);
    want << cd(-6.0, 0.0), cd(-2.0, -1.5), cd(-2.0, 1.5), cd(0.0, 0.0);
    for (int i = 0; i < 4; ++i) EXPECT_LT(std::abs(ev(i) - want(i)), 1e-6 * (1 + std::abs(want(i)))) << i;
    // The formula itself, evaluated another way (a full-pivot LU solve, no inverse): S = e4^T Wc^-1 P(A).
    Eigen::MatrixXd Wc(4, 4);
    Wc << s.B, s.A * s.B, s.A * s.A * s.B, s.A * s.A * s.A * s.B;
    Eigen::MatrixXcd P = Eigen::MatrixXcd::Identity(4, 4);
    for (int i = 0; i < 3; ++i) P *= s.A.cast<cd>() - poles(i) * Eigen::MatrixXcd::Identity(4, 4);
    const Eigen::RowVectorXd want_S = Eigen::RowVector4d(0, 0, 0, 1) * Wc.fullPivLu().solve(P.real());
    EXPECT_LT((S - want_S).norm(), 1e-9 * want_S.norm());
  }
}

TEST(SlidingSurface, RejectsWrongSizesAndUncontrollablePairs) {
  const StateSpace s = analytic_cartpole(CartPoleParameters{});
  Eigen::VectorXcd two(2);
  two << -1.0, -2.0;
  EXPECT_THROW(sliding_surface(s.A, s.B, two), DesignError);
  EXPECT_THROW(sliding_surface(s.A, Eigen::MatrixXd::Identity(4, 2), Eigen::VectorXcd::Constant(3, -1.0)), DesignError);
  // Two decoupled integrators driven by one input: the second is unreachable.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2), B(2, 1);
  B << 1.0, 0.0;
  EXPECT_THROW(sliding_surface(A, B, Eigen::VectorXcd::Constant(1, -1.0)), DesignError);
}

TEST(SymmetricPsd, KnownMatrices) {
  EXPECT_TRUE(is_symmetric_psd(Eigen::Matrix4d::Identity()));
  EXPECT_TRUE(is_symmetric_psd(Eigen::Vector4d(1000, 0, 1000, 0).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(is_symmetric_psd(Eigen::Matrix4d::Zero()));
  Eigen::Matrix2d q2;
  q2 << 2.0, 1.0, 1.0, 2.0;  // eigenvalues 1 and 3
  EXPECT_TRUE(is_symmetric_psd(q2));
  q2 << 1.0, 2.0, 2.0, 1.0;  // eigenvalues -1 and 3
  EXPECT_FALSE(is_symmetric_psd(q2));
  // Nearly singular PSD: a rank-one v v^T, whose three zero eigenvalues come out as rounding of either sign.
  const Eigen::Vector4d v(0.3, -1.7, 2.9, 0.011);
  EXPECT_TRUE(is_symmetric_psd(v * v.transpose()));
  // Rank one plus a tiny positive part, and a negative part at rounding level (below 1e-12 ||M||): PSD.
  EXPECT_TRUE(is_symmetric_psd(v * v.transpose() + 1e-15 * Eigen::Matrix4d::Identity()));
  EXPECT_TRUE(is_symmetric_psd(Eigen::Vector4d(1.0, 1.0, 1.0, -1e-14).asDiagonal().toDenseMatrix()));
  // Slightly indefinite: one eigenvalue -1e-6 ||M||, far above rounding.
  Eigen::Matrix4d U = Eigen::Matrix4d::Identity();
  U.topLeftCorner(2, 2) << std::cos(0.7), -std::sin(0.7), std::sin(0.7), std::cos(0.7);
  const Eigen::Matrix4d indefinite = U * Eigen::Vector4d(1.0, 2.0, 3.0, -1e-6).asDiagonal() * U.transpose();
  EXPECT_FALSE(is_symmetric_psd(indefinite));
  EXPECT_TRUE(is_symmetric_psd(indefinite, 1e-5));  // a looser tolerance accepts it
  // Not symmetric, not square.
  Eigen::Matrix2d a;
  a << 1.0, 0.5, 0.0, 1.0;
  EXPECT_FALSE(is_symmetric_psd(a));
  EXPECT_FALSE(is_symmetric_psd(Eigen::MatrixXd::Identity(2, 3)));
}

TEST(PsdSqrt, SquaresBackToTheMatrix) {
  // A full-rank PSD matrix G G^T and a rank-deficient one.
  Eigen::Matrix4d G;
  G << 1.0, 0.2, -0.3, 0.0, 0.5, 2.0, 0.1, 0.4, -1.0, 0.0, 3.0, 0.2, 0.3, 0.7, -0.2, 0.9;
  const Eigen::Matrix4d full = G * G.transpose(), rank2 = G.leftCols(2) * G.leftCols(2).transpose();
  for (const Eigen::Matrix4d& M : {full, rank2}) {
    const Eigen::MatrixXd S = psd_sqrt(M);
    EXPECT_LT((S - S.transpose()).norm(), 1e-12 * S.norm());
    EXPECT_LT((S * S - M).norm(), 1e-12 * M.norm());
    EXPECT_TRUE(is_symmetric_psd(S, 1e-9));
  }
  // Closed forms: diag(4, 9, 0) -> diag(2, 3, 0); v v^T -> v v^T / |v|.
  const Eigen::MatrixXd d = psd_sqrt(Eigen::Vector3d(4.0, 9.0, 0.0).asDiagonal().toDenseMatrix());
  EXPECT_LT((d - Eigen::Vector3d(2.0, 3.0, 0.0).asDiagonal().toDenseMatrix()).norm(), 1e-15);
  const Eigen::Vector3d v(1.0, -2.0, 2.0);  // |v| = 3
  EXPECT_LT((psd_sqrt(v * v.transpose()) - v * v.transpose() / 3.0).norm(), 1e-14);
}

TEST(PsdSqrt, RelativeFloorDropsRoundingEigenvalues) {
  const Eigen::MatrixXd M = Eigen::Vector2d(1.0, 1e-14).asDiagonal().toDenseMatrix();
  EXPECT_NEAR(psd_sqrt(M)(1, 1), 1e-7, 1e-20);       // no floor: sqrt of every positive eigenvalue
  EXPECT_EQ(psd_sqrt(M, 1e-12)(1, 1), 0.0);          // below 1e-12 max|eig|: treated as 0
  EXPECT_NEAR(psd_sqrt(M, 1e-12)(0, 0), 1.0, 1e-15);
  // Negative rounding eigenvalues never give NaN.
  const Eigen::MatrixXd N = Eigen::Vector2d(1.0, -1e-17).asDiagonal().toDenseMatrix();
  EXPECT_TRUE(psd_sqrt(N).allFinite());
  EXPECT_EQ(psd_sqrt(N)(1, 1), 0.0);
}

TEST(PolesReIm, RowsAreRealAndImaginaryParts) {
  Eigen::VectorXcd p(3);
  p << cd(-1.0, 2.0), cd(-1.0, -2.0), cd(-4.5, 0.0);
  const Eigen::MatrixXd m = poles_re_im(p);
  ASSERT_EQ(m.rows(), 3);
  ASSERT_EQ(m.cols(), 2);
  EXPECT_EQ(m(0, 0), -1.0);
  EXPECT_EQ(m(0, 1), 2.0);
  EXPECT_EQ(m(1, 1), -2.0);
  EXPECT_EQ(m(2, 0), -4.5);
  EXPECT_EQ(m(2, 1), 0.0);
  EXPECT_EQ(poles_re_im(Eigen::VectorXcd()).rows(), 0);
}

TEST(MeasuredPlant, KeepsTheDynamicsAndMeasuresThroughC) {
  const StateSpace s = analytic_cartpole(CartPoleParameters{});
  const Eigen::MatrixXd C = output_matrix({"x", "theta"});
  const StateSpace m = measured_plant(s, C);
  EXPECT_EQ(m.A, s.A);
  EXPECT_EQ(m.B, s.B);
  EXPECT_EQ(m.C, C);
  ASSERT_EQ(m.D.rows(), 2);
  ASSERT_EQ(m.D.cols(), 1);
  EXPECT_EQ(m.D.norm(), 0.0);
  EXPECT_THROW(measured_plant(s, Eigen::MatrixXd::Identity(2, 3)), std::invalid_argument);
}
