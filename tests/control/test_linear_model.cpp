#include "control/linear_model.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <stdexcept>

#include "control/lti.hpp"
#include "presets.hpp"

using namespace ipbench::control;

namespace {

using ipbench::test::ctms;

/// Index of the eigenvalue closest to z.
std::complex<double> closest(const Eigen::VectorXcd& ev, std::complex<double> z) {
  Eigen::Index i = 0;
  (ev.array() - z).abs().minCoeff(&i);
  return ev(i);
}

}  // namespace

TEST(LinearModel, StateIndexNames) {
  EXPECT_EQ(state_index("x"), 0);
  EXPECT_EQ(state_index("x_dot"), 1);
  EXPECT_EQ(state_index("theta"), 2);
  EXPECT_EQ(state_index("theta_dot"), 3);
  EXPECT_EQ(state_index("phi"), -1);
}

TEST(LinearModel, PsiOfBothPresets) {
  // (M+m)(I+m l^2) - (m l)^2 with M = 0.5, m = 0.2, l = 0.3.
  EXPECT_NEAR(cartpole_psi({}), 0.7 * 0.318 - 0.0036, 1e-15);
  EXPECT_NEAR(cartpole_psi(ctms()), 0.7 * 0.024 - 0.0036, 1e-15);
}

TEST(LinearModel, CtmsMatricesByHand) {
  // psi = 0.0132 and J = I + m l^2 = 0.024 make every entry a ratio of small integers.
  const StateSpace s = analytic_cartpole(ctms());
  Eigen::Matrix4d A;
  A << 0, 1, 0, 0,
       0, -2.0 / 11, 147.0 / 55, 0,
       0, 0, 0, 1,
       0, -5.0 / 11, 343.0 / 11, 0;
  const Eigen::Vector4d B(0, 20.0 / 11, 0, 50.0 / 11);
  EXPECT_LT((s.A - A).norm(), 1e-12);
  EXPECT_LT((s.B - B).norm(), 1e-12);
  EXPECT_TRUE(s.C.isIdentity(0.0));
  EXPECT_TRUE(s.D.isZero(0.0));
  EXPECT_EQ(s.D.rows(), 4);
  EXPECT_EQ(s.D.cols(), 1);
  EXPECT_EQ(s.states(), 4);
  EXPECT_EQ(s.inputs(), 1);
  EXPECT_EQ(s.outputs(), 4);
}

TEST(LinearModel, CtmsOpenLoopPoles) {
  const Eigen::VectorXcd ev = sorted_eigenvalues(analytic_cartpole(ctms()).A);
  ASSERT_EQ(ev.size(), 4);
  const double expected[] = {-5.6041, -0.1428, 0.0, 5.5651};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(ev(i).real(), expected[i], 1e-3);
    EXPECT_NEAR(ev(i).imag(), 0.0, 1e-12);
  }
}

TEST(LinearModel, PaperPresetOpenLoopPoles) {
  const StateSpace s = analytic_cartpole({});
  const Eigen::VectorXcd ev = sorted_eigenvalues(s.A);
  ASSERT_EQ(ev.size(), 4);
  EXPECT_NEAR(closest(ev, 1.37).real(), 1.37, 5e-3);
  EXPECT_NEAR(closest(ev, -1.37).real(), -1.37, 5e-3);
  EXPECT_NEAR(std::abs(closest(ev, 0.0)), 0.0, 1e-12);
  // The slow cart mode sits near -b/(M+m) = -0.1429, just inside -J b / psi = -0.1452 (the A(1,1) entry).
  EXPECT_NEAR(closest(ev, -0.145).real(), -0.1428, 1e-3);
  EXPECT_LT(ev.imag().cwiseAbs().maxCoeff(), 1e-12);
  // det(sI - A) = s [(s - a11)(s^2 - a32) - a12 a31] for this sparsity pattern.
  const double a11 = s.A(1, 1), a12 = s.A(1, 2), a31 = s.A(3, 1), a32 = s.A(3, 2);
  for (Eigen::Index i = 0; i < 4; ++i) {
    const std::complex<double> z = ev(i);
    EXPECT_LT(std::abs(z * ((z - a11) * (z * z - a32) - a12 * a31)), 1e-12);
  }
}

TEST(LinearModel, NonPositivePsiThrows) {
  CartPoleParameters p;
  p.pole_inertia_kgm2 = 0.0;
  p.cart_mass_kg = 0.0;  // psi = m (m l^2) - (m l)^2 = 0
  EXPECT_THROW(analytic_cartpole(p), std::invalid_argument);
}

TEST(LinearModel, OutputMatrixPicksRows) {
  const Eigen::MatrixXd C = output_matrix({"theta", "x"});
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(2, 4);
  expected(0, 2) = 1.0;
  expected(1, 0) = 1.0;
  EXPECT_TRUE(C == expected);
  EXPECT_TRUE(output_matrix({"x", "x_dot", "theta", "theta_dot"}) == Eigen::MatrixXd::Identity(4, 4));
  EXPECT_EQ(output_matrix({}).rows(), 0);
}

TEST(LinearModel, OutputMatrixUnknownNameThrows) {
  EXPECT_THROW(output_matrix({"x", "alpha"}), std::invalid_argument);
  EXPECT_THROW(output_matrix({"X"}), std::invalid_argument);
}
