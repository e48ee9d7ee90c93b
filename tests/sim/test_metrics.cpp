// Metrics on signals whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/metrics.hpp"
#include "test_helpers.hpp"

using namespace ipbench::sim;

namespace {
// The metric options of a scenario without a metrics: block (src/sim/scenario_defaults.yaml).
MetricOptions default_options() {
  ScenarioOverrides o;
  o.require_controllers = false;
  return ipbench::test::scenario_from("{}", o).metrics;
}

struct Signal {
  std::vector<double> t, x, theta, u;
  TraceView view(double dt) const { return {t.data(), x.data(), theta.data(), u.data(), t.size(), dt}; }
};
// A damped oscillation starting at t0: theta = A e^{-a (t - t0)} sin(w (t - t0)).
Signal damped(double dt, double T, double t0, double A, double a, double w) {
  Signal s;
  for (double t = 0; t < T - 1e-12; t += dt) {
    s.t.push_back(t);
    const double tau = t - t0;
    s.theta.push_back(tau < 0 ? 0.0 : A * std::exp(-a * tau) * std::sin(w * tau));
    s.x.push_back(0.0);
    s.u.push_back(tau < 0 ? 0.0 : 2.0);
  }
  return s;
}
}  // namespace

TEST(Metrics, DampedSineOvershootUndershootSettling) {
  const double dt = 1e-4, t0 = 1.0, A = 0.1, a = 2.0, w = 2 * M_PI;
  const Signal s = damped(dt, 8.0, t0, A, a, w);
  MetricOptions opt = default_options();
  opt.band_floor_rad = 0.0;
  const Metrics m = compute_metrics(s.view(dt), t0, 0.0, opt);
  // Peak of A e^{-a tau} sin(w tau): tan(w tau) = w / a.
  const double tau_peak = std::atan(w / a) / w;
  const double peak = A * std::exp(-a * tau_peak) * std::sin(w * tau_peak);
  EXPECT_NEAR(m.overshoot_rad, peak, 1e-6);
  const double trough = A * std::exp(-a * (tau_peak + M_PI / w)) * std::sin(w * tau_peak);
  EXPECT_NEAR(m.undershoot_rad, trough, 1e-6);
  EXPECT_NEAR(m.max_abs_theta_rad, peak, 1e-6);
  EXPECT_NEAR(m.settling_band_rad, 0.02 * peak, 1e-8);
  // The envelope crosses the band at tau = ln(A / band) / a; the last exit is within one half period before it.
  const double envelope_cross = std::log(A / m.settling_band_rad) / a;
  EXPECT_TRUE(m.settled);
  EXPECT_LE(m.settling_time_s, envelope_cross + 1e-3);
  EXPECT_GE(m.settling_time_s, envelope_cross - M_PI / w);
  EXPECT_EQ(m.last_band_exit_s, m.settling_time_s);  // the tuner's settling objective is the settling time when settled
  EXPECT_NEAR(m.control_energy, 4.0 * (8.0 - t0), 1e-3);  // u = 2 N from t0 on
  EXPECT_NEAR(m.max_abs_u, 2.0, 1e-12);
}

TEST(Metrics, NegativeFirstExcursionSwapsSides) {
  const double dt = 1e-3;
  Signal s = damped(dt, 6.0, 1.0, -0.05, 3.0, 5.0);
  const Metrics m = compute_metrics(s.view(dt), 1.0, 0.0, default_options());
  EXPECT_GT(m.overshoot_rad, m.undershoot_rad);  // the first excursion is negative, and it is the larger one
  EXPECT_NEAR(m.overshoot_rad, m.max_abs_theta_rad, 1e-12);
}

TEST(Metrics, NotSettledWhenStillOutsideBandAtTheEnd) {
  const double dt = 1e-3;
  Signal s = damped(dt, 3.0, 1.0, 0.1, 0.0, 2.0);  // undamped
  const Metrics m = compute_metrics(s.view(dt), 1.0, 0.0, default_options());
  EXPECT_FALSE(m.settled);
  EXPECT_TRUE(std::isnan(m.settling_time_s));
  // Undamped, the last exit from the band is within a quarter period (2 rad/s) of the end: 2 s after the onset.
  EXPECT_LE(m.last_band_exit_s, 2.0 + 1e-9);
  EXPECT_GE(m.last_band_exit_s, 2.0 - M_PI / 4.0);
}

TEST(Metrics, SteadyStateErrorIsMeanOverLastWindow) {
  const double dt = 1e-3;
  Signal s;
  for (int k = 0; k < 5000; ++k) {
    s.t.push_back(k * dt);
    s.theta.push_back(k >= 4000 ? 0.002 : 0.0);
    s.x.push_back(k >= 4000 ? 0.3 : 0.0);
    s.u.push_back(0);
  }
  const Metrics m = compute_metrics(s.view(dt), 0.0, 0.1, default_options());
  EXPECT_NEAR(m.steady_state_error_rad, 0.002, 1e-12);
  EXPECT_NEAR(m.steady_state_error_x_m, 0.2, 1e-12);
}

TEST(Metrics, ZeroResponseSettlesImmediately) {
  const double dt = 1e-3;
  Signal s = damped(dt, 4.0, 1.0, 0.0, 1.0, 1.0);
  const Metrics m = compute_metrics(s.view(dt), 1.0, 0.0, default_options());
  EXPECT_TRUE(m.settled);
  EXPECT_EQ(m.settling_time_s, 0.0);
  EXPECT_EQ(m.overshoot_rad, 0.0);
}

TEST(Metrics, Median) {
  std::vector<double> v{5, 1, 4, 2, 3};
  EXPECT_EQ(median_in_place(v), 3.0);
  std::vector<double> w{4, 1, 3, 2};
  EXPECT_EQ(median_in_place(w), 2.5);
}

TEST(Metrics, SteadyStateErrorFollowsATimeVaryingReference) {
  // x tracks r(t) = 0.1 sin(t) with a constant 2 mm offset: the error is 2 mm whatever r does.
  Signal s;
  std::vector<double> r;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * 1e-3;
    s.t.push_back(t);
    r.push_back(0.1 * std::sin(t));
    s.x.push_back(r.back() + 0.002);
    s.theta.push_back(0.0);
    s.u.push_back(0.0);
  }
  TraceView v = s.view(1e-3);
  v.x_ref = r.data();
  EXPECT_NEAR(compute_metrics(v, 0.0, 0.0, default_options()).steady_state_error_x_m, 0.002, 1e-12);
}
