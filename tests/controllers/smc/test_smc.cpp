// The smc controller: the sliding surface's poles, the invariance of the surface and the reaching condition on the
// linear model, the boundary layer against the noise the estimator passes, chattering with and without the layer,
// the impulse_1N acceptance run, and its errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/controller_test_helpers.hpp"
#include "control/lti.hpp"
#include "control/riccati.hpp"
#include "controllers/common/kalman_estimator.hpp"
#include "controllers/smc/smc.hpp"

using namespace ipbench;
using controllers::SmcController;
using test::configure;
using test::gain;
using test::scalar;

namespace {

const SmcController& smc(const test::Configured& c) { return dynamic_cast<const SmcController&>(*c.cc.controller); }

/// RK4 step of x' = A x + B (law(x) + d).
Eigen::Vector4d rk4(const Eigen::Matrix4d& A, const Eigen::Vector4d& B, const SmcController& k, const Eigen::Vector4d& x,
                    double d, double h) {
  const auto f = [&](const Eigen::Vector4d& z) -> Eigen::Vector4d { return A * z + B * (k.law(z) + d); };
  const Eigen::Vector4d k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
  return x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

}  // namespace

TEST(SmcController, SlidingPolesAreTheLqrSlowPairAndTheFastModulus) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("smc", preset);
    const DesignReport r = c.report();
    const control::StateSpace& p = c.cc.context.plant;
    const control::LqrDesign lqr = control::design_lqr(p.A, p.B, gain(r, "surface_Q"), gain(r, "surface_R"));
    const Eigen::VectorXcd& lp = lqr.care.closed_loop_poles;  // two complex pairs for both presets
    const std::complex<double> slow = std::abs(lp(0)) < std::abs(lp(3)) ? lp(0) : lp(3);
    const double fast = std::max(std::abs(lp(0)), std::abs(lp(3)));
    const Eigen::RowVector4d S = smc(c).surface();
    EXPECT_NEAR(S.dot(p.B.col(0)), 1.0, 1e-12) << preset;
    const Eigen::VectorXcd ev = control::sorted_eigenvalues((Eigen::Matrix4d::Identity() - p.B * S) * p.A);
    // Sorted by real part: -fast, the slow pair, 0.
    EXPECT_NEAR(ev(0).real(), -fast, 1e-8 * fast) << preset;
    EXPECT_LT(std::abs(ev(1) - std::conj(slow)) * std::abs(ev(2) - slow), 1e-12) << preset;
    EXPECT_NEAR(std::abs(ev(3)), 0.0, 1e-9) << preset;
    EXPECT_NEAR(scalar(r, "reaching_rate_per_s"), fast, 1e-9 * fast) << preset;
    EXPECT_NEAR(scalar(r, "switching_gain_N"), 1.5, 1e-12) << preset;
  }
}

TEST(SmcController, SurfaceIsInvariantAndTheLayerHoldsAMatchedDisturbance) {
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("smc", preset);
    const SmcController& k = smc(c);
    const Eigen::Matrix4d A = c.cc.context.plant.A;
    const Eigen::Vector4d B = c.cc.context.plant.B.col(0);
    const double phi = scalar(c.report(), "boundary_layer");
    // Start on the surface: x0 - B (S x0) has s = 0 because S B = 1.
    Eigen::Vector4d x(0.05, -0.1, 0.03, 0.2);
    x -= B * k.surface().dot(x);
    const double x0 = x.norm();
    double worst = 0.0;
    for (int i = 0; i < 30000; ++i) {  // 3 s
      x = rk4(A, B, k, x, 0.0, 1e-4);
      worst = std::max(worst, std::abs(k.surface().dot(x)));
    }
    EXPECT_LT(worst, 1e-10 * x0 * k.surface().norm()) << preset;  // s stays 0: invariance
    EXPECT_LT(x.norm(), 0.1 * x0) << preset;                        // and the sliding motion decays
    // A matched force of the design bound, sign flipping every 0.3 s: s never leaves the layer.
    x.setZero();
    worst = 0.0;
    for (int i = 0; i < 30000; ++i) {
      const double d = ((i / 3000) % 2 ? -1.0 : 1.0);
      x = rk4(A, B, k, x, d, 1e-4);
      worst = std::max(worst, std::abs(k.surface().dot(x)));
    }
    EXPECT_LT(worst, phi) << preset;
  }
}

TEST(SmcController, ReachingConditionHoldsOutsideTheLayer) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("smc", preset);
    const SmcController& k = smc(c);
    const DesignReport r = c.report();
    const double phi = scalar(r, "boundary_layer"), kk = scalar(r, "switching_gain_N");
    const double bound = 1.0;  // reaching.disturbance_bound_N
    const Eigen::Matrix4d A = c.cc.context.plant.A;
    const Eigen::Vector4d B = c.cc.context.plant.B.col(0);
    int checked = 0;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector4d x(0.1 * n(rng), 0.3 * n(rng), 0.05 * n(rng), 0.5 * n(rng));
      const double s = k.surface().dot(x);
      if (std::abs(s) <= phi) continue;
      ++checked;
      for (double d : {-bound, bound, bound * (2.0 * (i % 7) / 6.0 - 1.0)}) {
        const double s_dot = k.surface().dot(A * x + B * (k.law(x) + d));
        // s s' <= -(k - |S B| bound) |s|: the surface is reached in finite time despite the disturbance.
        EXPECT_LE(s * s_dot, -(kk - bound) * std::abs(s) + 1e-9 * std::abs(s)) << preset;
      }
    }
    EXPECT_GT(checked, 100) << preset;
  }
}

TEST(SmcController, BoundaryLayerCoversTheEstimatorNoise) {
  // sigma_s from the discrete Lyapunov equation of the estimator against a Monte-Carlo run of the same filter fed
  // with the scenario's white sensor noise (y = noise only: the estimate is then the noise-driven error).
  for (const std::string preset : {"paper", "ctms"}) {
    const auto c = configure("smc", preset);
    const DesignReport r = c.report();
    controllers::KalmanEstimator est;
    ConfigBlock block(load_yaml_string("{process_noise: 1.0, measurement_noise: 1.0e-4}", "est"),
                      std::make_shared<ConfigSource>(), "estimator");
    est.configure(block, c.cc.context);
    EXPECT_LT((est.L() - gain(r, "L")).norm(), 1e-12 * est.L().norm());
    const Eigen::RowVector4d S = smc(c).surface();
    const std::vector<double>& sd = c.cc.context.noise_std;
    ASSERT_EQ(sd.size(), 2u);
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    double sum2 = 0.0;
    const int N = 400000, burn = 2000;
    for (int i = 0; i < N + burn; ++i) {
      const double y[2] = {sd[0] * n(rng), sd[1] * n(rng)};
      est.update(y, 0.0);
      if (i >= burn) sum2 += std::pow(S.dot(est.estimate()), 2);
    }
    const double sigma_mc = std::sqrt(sum2 / N);
    EXPECT_NEAR(scalar(r, "sigma_s_noise"), sigma_mc, 0.03 * sigma_mc) << preset;
    EXPECT_GE(scalar(r, "boundary_layer"), 3.0 * scalar(r, "sigma_s_noise") * (1 - 1e-12)) << preset;
    EXPECT_GE(scalar(r, "boundary_layer"), 2.0 * scalar(r, "switching_gain_N") * 0.01 * (1 - 1e-12)) << preset;
    EXPECT_LT(scalar(r, "layer_sampled_loop_spectral_radius"), 1.0) << preset;
  }
}

TEST(SmcController, EstimatorIsTheKalmanFilterOfTheMeasuredOutputs) {
  const auto c = configure("smc", "paper");
  const DesignReport r = c.report();
  const control::KalmanDesign kf = control::design_kalman(c.cc.context.plant.A, c.cc.context.plant.B,
                                                          c.cc.context.output_matrix, gain(r, "process_noise"),
                                                          gain(r, "measurement_noise"));
  EXPECT_LT((gain(r, "L") - kf.L).norm(), 1e-9 * kf.L.norm());
  EXPECT_FALSE(r.state_space.has_value());  // switching law: no LTI form
}

TEST(SmcController, KeepsThetaInTheStableRangeThroughImpulse1NAndTheLayerCutsChattering) {
  for (const std::string preset : {"paper", "ctms"}) {
    const sim::RunResult r = test::run_impulse("smc", preset);
    test::expect_impulse_ok(r, preset);
    // Without a layer (pure sign switching at the control rate) the force chatters far more.
    const sim::RunResult bare = test::run_impulse(
        "smc", preset,
        {"controllers.smc.boundary_layer.noise_sigmas=0", "controllers.smc.boundary_layer.sample_factor=0",
         "controllers.smc.boundary_layer.min_width=1.0e-9"});
    EXPECT_GT(bare.metrics.total_variation_u, 2.0 * r.metrics.total_variation_u) << preset;
  }
}

TEST(SmcController, BadBlocksAreConfigErrors) {
  EXPECT_THROW(configure("smc", "paper", "{surface: {R: 0}}"), ConfigError);
  EXPECT_THROW(configure("smc", "paper", "{surface: {Q: {diag: [1, 0, -1, 0]}}}"), ConfigError);
  EXPECT_THROW(configure("smc", "paper", "{reaching: {disturbance_bound_N: -1}}"), ConfigError);
  EXPECT_THROW(configure("smc", "paper", "{reaching: {rate_per_s: -2}}"), ConfigError);
  EXPECT_THROW(configure("smc", "paper", "{boundary_layer: {min_width: 0}}"), ConfigError);
  EXPECT_THROW(configure("smc", "paper", "{estimator: {measurement_noise: [1, 2, 3]}}"), ConfigError);
  EXPECT_THROW(configure("smc", "paper", "{reaching: {gain: 3}}"), ConfigError);
  EXPECT_THROW(configure("smc", "paper", "{surface: 5}"), ConfigError);
}
