// Frequency responses and loop margins against closed-form answers.
#include <gtest/gtest.h>

#include <cmath>

#include "control/frequency.hpp"

using namespace ipbench::control;

namespace {
// 1 / (s + 1)^3 in controllable canonical form.
StateSpace triple_lag() {
  StateSpace s;
  s.A = Eigen::MatrixXd(3, 3);
  s.A << 0, 1, 0, 0, 0, 1, -1, -3, -3;
  s.B = Eigen::MatrixXd::Zero(3, 1);
  s.B(2, 0) = 1;
  s.C = Eigen::MatrixXd::Zero(1, 3);
  s.C(0, 0) = 1;
  s.D = Eigen::MatrixXd::Zero(1, 1);
  return s;
}
StateSpace static_gain(double k) {
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(0, 0);
  s.B = Eigen::MatrixXd::Zero(0, 1);
  s.C = Eigen::MatrixXd::Zero(1, 0);
  s.D = Eigen::MatrixXd::Constant(1, 1, k);
  return s;
}
}  // namespace

TEST(Frequency, ResponseOfATripleLag) {
  const StateSpace p = triple_lag();
  for (double w : {0.1, 1.0, 7.0}) {
    const std::complex<double> g = frequency_response(p, w)(0, 0);
    const std::complex<double> expected = 1.0 / std::pow(std::complex<double>(1.0, w), 3);
    EXPECT_NEAR(std::abs(g - expected), 0.0, 1e-12);
  }
}

TEST(Frequency, MarginsOfKOverSPlusOneCubed) {
  // L = k / (s+1)^3 with k = 2 (controller u = -2 y): phase -180 deg at w = sqrt(3) where |L| = k/8, so the gain
  // margin is 20 log10(8/k) = 12.04 dB; |L| = 1 at w = sqrt(k^(2/3) - 1), phase margin 180 - 3 atan(w).
  const double k = 2.0;
  const LoopMargins m = loop_margins(triple_lag(), static_gain(-k));
  EXPECT_NEAR(m.gain_margin_dB, 20 * std::log10(8 / k), 1e-6);
  EXPECT_NEAR(m.gain_margin_freq_rad_s, std::sqrt(3.0), 1e-6);
  const double wc = std::sqrt(std::pow(k, 2.0 / 3.0) - 1);
  EXPECT_NEAR(m.phase_margin_freq_rad_s, wc, 1e-6);
  EXPECT_NEAR(m.phase_margin_deg, 180 - 3 * std::atan(wc) * 180 / M_PI, 1e-5);
}

TEST(Frequency, ClosedLoopSystemFromDisturbanceMatchesTheFormula) {
  // Closed loop of P = 1/(s+1)^3 with u = -k y: from a disturbance at the plant input to y it is P / (1 + k P).
  const double k = 2.0;
  const StateSpace p = triple_lag();
  const StateSpace cl = closed_loop_system(p, static_gain(-k), p.B, p.C);
  for (double w : {0.3, 2.0}) {
    const std::complex<double> P = 1.0 / std::pow(std::complex<double>(1.0, w), 3);
    EXPECT_NEAR(std::abs(frequency_response(cl, w)(0, 0) - P / (1.0 + k * P)), 0.0, 1e-12);
  }
}
