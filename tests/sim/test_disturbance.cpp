// Disturbance terms against their definitions.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/disturbance.hpp"

using namespace ipbench;
using namespace ipbench::sim;

namespace {
DisturbanceSet parse(const std::string& yaml) {
  auto src = std::make_shared<ConfigSource>();
  src->file = "d.yaml";
  ConfigBlock top(YAML::Load(yaml), src, "");
  DisturbanceSet d = DisturbanceSet::parse(top.child_list("disturbances"));
  top.finish();
  return d;
}
}  // namespace

TEST(Disturbance, PulseStepSineAndImpulseCompose) {
  DisturbanceSet d = parse(
      "disturbances:\n"
      "  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}\n"
      "  - {type: step, start_s: 2.0, amplitude_N: 0.5}\n"
      "  - {type: sine, start_s: 3.0, amplitude_N: 2.0, frequency_Hz: 1.0}\n"
      "  - {type: impulse, time_s: 0.5, impulse_Ns: 0.3}\n");
  d.prepare(1, 5.0);
  EXPECT_EQ(d.force_N(0.99), 0.0);
  EXPECT_EQ(d.force_N(1.05), 1.0);
  EXPECT_EQ(d.force_N(1.1001), 0.0);
  EXPECT_EQ(d.force_N(2.5), 0.5);
  EXPECT_NEAR(d.force_N(3.25), 0.5 + 2.0, 1e-12);
  EXPECT_NEAR(d.impulse_Ns(0.4995, 0.5005), 0.3, 1e-15);
  EXPECT_EQ(d.impulse_Ns(0.5005, 0.6), 0.0);
  EXPECT_DOUBLE_EQ(d.onset_s(), 0.5);
  // Integral of the pulse by the midpoint rule used by the runner: exactly 1 N * 0.1 s.
  double integral = 0.0;
  const double dt = 1e-3;
  for (int k = 0; k < 1500; ++k) integral += d.force_N((k + 0.5) * dt) * dt;
  EXPECT_NEAR(integral, 0.1, 1e-12);
}

TEST(Disturbance, StochasticForceIsARandomWalkWithTheGivenIntensity) {
  // F(t) = int eps: Var F(t) = q t for white noise of PSD q. Check over many seeds.
  const double q = 0.2, T = 2.0;
  double sum = 0.0, sum_sq = 0.0;
  const int runs = 2000;
  for (int seed = 0; seed < runs; ++seed) {
    DisturbanceSet d = parse("disturbances: [{type: stochastic, intensity_N2ps: 0.2, sample_time_s: 0.01}]");
    d.prepare(static_cast<std::uint64_t>(seed), T + 1.0);
    const double f = d.force_N(T);
    sum += f;
    sum_sq += f * f;
  }
  const double mean = sum / runs, var = sum_sq / runs - mean * mean;
  EXPECT_NEAR(mean, 0.0, 4.0 * std::sqrt(q * T / runs));
  EXPECT_NEAR(var / (q * T), 1.0, 0.1);  // chi-square spread at 2000 samples is about 3 %
}

TEST(Disturbance, StochasticIsDeterministicPerSeedAndContinuous) {
  DisturbanceSet a = parse("disturbances: [{type: stochastic, intensity_N2ps: 1.0, sample_time_s: 0.05}]");
  DisturbanceSet b = a;
  a.prepare(42, 3.0);
  b.prepare(42, 3.0);
  for (double t = 0; t < 3.0; t += 0.0137) EXPECT_EQ(a.force_N(t), b.force_N(t));
  // Continuous at a knot (it is an integral).
  EXPECT_NEAR(a.force_N(0.1 - 1e-9), a.force_N(0.1 + 1e-9), 1e-6);
}

TEST(Disturbance, BadEntriesAreRejectedWithKey) {
  EXPECT_THROW(parse("disturbances: [{type: laser}]"), ConfigError);
  EXPECT_THROW(parse("disturbances: [{type: pulse, start_s: 1, duration_s: 0, amplitude_N: 1}]"), ConfigError);
  EXPECT_THROW(parse("disturbances: [{type: pulse, start_s: 1, duration_s: 1, amplitude_N: 1, colour: red}]"),
               ConfigError);
  try {
    parse("disturbances:\n  - {type: pulse, start_s: 1, duration_s: -1, amplitude_N: 1}\n");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("d.yaml:2: disturbances[0].duration_s"), std::string::npos) << e.what();
  }
}
