// control::KalmanFilter against independent facts: the filter Riccati equation holds, L = P C^T Rv^-1, the
// discrete update is the exact zero-order hold of the continuous observer (checked by fine RK4 integration, not by
// a matrix exponential), the LTI forms and the noise covariance solve their defining equations.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "control/kalman_filter.hpp"
#include "control/linear_model.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "presets.hpp"

using namespace ipbench::control;

namespace {

using ipbench::test::ctms;

struct Case {
  StateSpace plant;
  Eigen::MatrixXd C, Rv;
  double q = 1.0, period_s = 0.01;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const CartPoleParameters& p : {CartPoleParameters{}, ctms()}) {
    Case c;
    c.plant = analytic_cartpole(p);
    c.C = output_matrix({"x", "theta"});
    c.Rv = Eigen::Matrix2d::Identity() * 1e-4;
    out.push_back(c);
    c.q = 0.01;  // lqr's README tuning: other intensities, a diagonal Rv with unequal entries
    c.Rv = Eigen::Vector2d(0.0025, 0.0004).asDiagonal();
    c.period_s = 0.02;
    out.push_back(c);
  }
  return out;
}

/// x_hat' = (A - L C) x_hat + B u + L y with u, y held, integrated over T by RK4 in many steps.
Eigen::Vector4d integrate_observer(const StateSpace& plant, const Eigen::MatrixXd& L, const Eigen::MatrixXd& C,
                                   const Eigen::Vector4d& x0, double u, const Eigen::VectorXd& y, double T) {
  const Eigen::Matrix4d F = plant.A - L * C;
  const Eigen::Vector4d g = plant.B.col(0) * u + L * y;
  const auto f = [&](const Eigen::Vector4d& x) -> Eigen::Vector4d { return F * x + g; };
  const int steps = 4000;
  const double h = T / steps;
  Eigen::Vector4d x = x0;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector4d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

}  // namespace

TEST(KalmanFilter, SolvesTheFilterRiccatiEquation) {
  for (const Case& c : cases()) {
    KalmanFilter kf;
    kf.design(c.plant, c.C, c.q, c.Rv, c.period_s);
    const Eigen::MatrixXd& P = kf.riccati_solution();
    const Eigen::MatrixXd& A = c.plant.A;
    const Eigen::MatrixXd W = c.plant.B * c.q * c.plant.B.transpose();
    // FARE: A P + P A^T + B q B^T - P C^T Rv^-1 C P = 0, P symmetric PSD, L = P C^T Rv^-1.
    const Eigen::MatrixXd res = A * P + P * A.transpose() + W - P * c.C.transpose() * c.Rv.inverse() * c.C * P;
    EXPECT_LT(res.norm(), 1e-9 * std::max(1.0, (A * P).norm()));
    EXPECT_LT((P - P.transpose()).norm(), 1e-12 * P.norm());
    EXPECT_TRUE(is_symmetric_psd(P, 1e-9));
    EXPECT_LT((kf.L() - P * c.C.transpose() * c.Rv.inverse()).norm(), 1e-9 * kf.L().norm());
    // The estimator poles are those of A - L C, all stable.
    const Eigen::VectorXcd ev = sorted_eigenvalues(A - kf.L() * c.C);
    ASSERT_EQ(kf.poles().size(), 4);
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(std::abs(kf.poles()(i) - ev(i)), 1e-9 * (1 + std::abs(ev(i))));
      EXPECT_LT(kf.poles()(i).real(), 0.0);
    }
  }
}

TEST(KalmanFilter, UpdateIsTheExactZeroOrderHoldOfTheContinuousObserver) {
  for (const Case& c : cases()) {
    KalmanFilter kf;
    kf.design(c.plant, c.C, c.q, c.Rv, c.period_s);
    EXPECT_EQ(kf.estimate().norm(), 0.0);
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    const double ys[3][2] = {{0.01, -0.02}, {0.03, 0.005}, {-0.01, 0.0}};
    const double us[3] = {0.5, -1.0, 2.0};
    for (int k = 0; k < 3; ++k) {
      kf.update(ys[k], us[k]);
      x = integrate_observer(c.plant, kf.L(), c.C, x, us[k], Eigen::Vector2d(ys[k][0], ys[k][1]), c.period_s);
      EXPECT_LT((kf.estimate() - x).norm(), 1e-10 * std::max(1.0, x.norm())) << k;
    }
    // The discrete matrices themselves: Phi = e^{(A - L C) T}, and a constant input's steady state agrees.
    const Eigen::Vector4d e1 = integrate_observer(c.plant, kf.L(), c.C, Eigen::Vector4d(1, 0, 0, 0), 0.0,
                                                  Eigen::Vector2d::Zero(), c.period_s);
    EXPECT_LT((kf.Phi().col(0) - e1).norm(), 1e-10);
    kf.reset();
    EXPECT_EQ(kf.estimate().norm(), 0.0);
  }
}

TEST(KalmanFilter, LtiFormsMatchTheirDefinitions) {
  const Case c = cases().front();
  KalmanFilter kf;
  kf.design(c.plant, c.C, c.q, c.Rv, c.period_s);
  const StateSpace s = kf.state_space();
  EXPECT_LT((s.A - (c.plant.A - kf.L() * c.C)).norm(), 1e-15);
  ASSERT_EQ(s.B.cols(), 3);
  EXPECT_EQ(s.B.col(0), c.plant.B.col(0));
  EXPECT_EQ(s.B.rightCols(2), kf.L());
  EXPECT_EQ(s.C, Eigen::MatrixXd::Identity(4, 4));
  EXPECT_EQ(s.D.norm(), 0.0);
  const Eigen::RowVector4d K(-1.0, -2.0, 30.0, 5.0);
  const StateSpace f = kf.feedback_controller(K);
  EXPECT_LT((f.A - (c.plant.A - c.plant.B * K - kf.L() * c.C)).norm(), 1e-12);
  EXPECT_EQ(f.B, kf.L());
  EXPECT_EQ(f.C, Eigen::MatrixXd(-K));
  EXPECT_EQ(f.D.rows(), 1);
  EXPECT_EQ(f.D.cols(), 2);
  // Separation: the loop of the measured plant with the observer-based controller has eig(A - B K) and eig(A - L C).
  const StateSpace m = kf.measured_plant();
  EXPECT_EQ(m.C, c.C);
  EXPECT_EQ(m.D.norm(), 0.0);
  const Eigen::VectorXcd cl = sorted_eigenvalues(closed_loop_matrix(m, f));
  Eigen::MatrixXd both = Eigen::MatrixXd::Zero(8, 8);
  both.topLeftCorner(4, 4) = c.plant.A - c.plant.B * K;
  both.bottomRightCorner(4, 4) = c.plant.A - kf.L() * c.C;
  const Eigen::VectorXcd sep = sorted_eigenvalues(both);
  for (int i = 0; i < 8; ++i) EXPECT_LT(std::abs(cl(i) - sep(i)), 1e-6 * (1 + std::abs(sep(i)))) << i;
}

TEST(KalmanFilter, NoiseCovarianceSolvesTheDiscreteLyapunovEquation) {
  for (const Case& c : cases()) {
    KalmanFilter kf;
    kf.design(c.plant, c.C, c.q, c.Rv, c.period_s);
    const std::vector<double> std_dev = {0.001, 0.0005};
    const Eigen::Matrix4d P = kf.noise_covariance(std_dev);
    const Eigen::Matrix2d N = Eigen::Vector2d(1e-6, 2.5e-7).asDiagonal();
    const Eigen::MatrixXd Gy = kf.Gamma_y();
    const Eigen::Matrix4d res = P - kf.Phi() * P * kf.Phi().transpose() - Gy * N * Gy.transpose();
    EXPECT_LT(res.norm(), 1e-12 * P.norm());
    EXPECT_TRUE(is_symmetric_psd(P, 1e-9));
    // No noise, no covariance; a missing entry counts as no noise on that output.
    EXPECT_EQ(kf.noise_covariance({0.0, 0.0}).norm(), 0.0);
    const Eigen::Matrix4d P1 = kf.noise_covariance({0.001});
    const Eigen::Matrix4d P1_want = kf.noise_covariance({0.001, 0.0});
    EXPECT_EQ((P1 - P1_want).norm(), 0.0);
  }
}

TEST(KalmanFilter, RejectsUndetectableOutputsAndWrongSizes) {
  const StateSpace s = analytic_cartpole(CartPoleParameters{});
  KalmanFilter kf;
  // Measuring only the velocities leaves the cart position's integrator (a pole at 0) unobservable.
  EXPECT_THROW(kf.design(s, output_matrix({"x_dot", "theta_dot"}), 1.0, Eigen::Matrix2d::Identity(), 0.01),
               DesignError);
  EXPECT_THROW(kf.design(s, Eigen::MatrixXd::Identity(2, 3), 1.0, Eigen::Matrix2d::Identity(), 0.01),
               std::invalid_argument);
  EXPECT_THROW(kf.design(s, output_matrix({"x"}), 1.0, Eigen::Matrix2d::Identity(), 0.01), DesignError);
}
