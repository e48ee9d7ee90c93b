// Disturbance terms against their definitions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "sim/disturbance.hpp"

using namespace ipbench;
using namespace ipbench::sim;

namespace {
DisturbanceSet parse(const std::string& yaml, double duration_s = std::numeric_limits<double>::infinity()) {
  auto src = std::make_shared<ConfigSource>();
  src->file = "d.yaml";
  ConfigBlock top(YAML::Load(yaml), src, "");
  DisturbanceSet d = DisturbanceSet::parse(top.child_list("disturbances"), duration_s);
  top.finish();
  return d;
}

std::string parse_error(const std::string& yaml, double duration_s = std::numeric_limits<double>::infinity()) {
  try {
    parse(yaml, duration_s);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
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

namespace {
const char* kTrain =
    "disturbances: [{type: pulse_train, start_s: 1.0, end_s: 2001.0, rate_per_s: 3, amplitude_N: 2.5,"
    " amplitude_min_N: 0.5, width_min_s: 0.02, width_max_s: 0.3}]";
}  // namespace

TEST(Disturbance, PulseTrainIsTheSeedsTheSameForEveryRunAndAnotherForAnotherSeed) {
  DisturbanceSet a = parse(kTrain), b = parse(kTrain), c = parse(kTrain);
  a.prepare(5, 3000.0);
  b.prepare(5, 3000.0);
  c.prepare(6, 3000.0);
  const Disturbance &da = a.items()[0], &db = b.items()[0], &dc = c.items()[0];
  ASSERT_GT(da.pulse_start_s.size(), 1000u);
  EXPECT_EQ(da.pulse_start_s, db.pulse_start_s);
  EXPECT_EQ(da.pulse_width_s, db.pulse_width_s);
  EXPECT_EQ(da.pulse_amplitude_N, db.pulse_amplitude_N);
  EXPECT_NE(da.pulse_start_s, dc.pulse_start_s);
  EXPECT_NE(da.pulse_amplitude_N, dc.pulse_amplitude_N);
  for (double t = 0.0; t < 50.0; t += 0.00937) ASSERT_EQ(a.force_N(t), b.force_N(t)) << t;
  // Drawn pulse after pulse: a shorter run has the same first pulses.
  DisturbanceSet shorter = parse(kTrain);
  shorter.prepare(5, 100.0);
  const Disturbance& ds = shorter.items()[0];
  ASSERT_GT(ds.pulse_start_s.size(), 100u);
  ASSERT_LT(ds.pulse_start_s.size(), da.pulse_start_s.size());
  for (std::size_t k = 0; k < ds.pulse_start_s.size(); ++k) {
    ASSERT_EQ(ds.pulse_start_s[k], da.pulse_start_s[k]) << k;
    ASSERT_EQ(ds.pulse_amplitude_N[k], da.pulse_amplitude_N[k]) << k;
  }
  // Its own stream: a stochastic force beside it is the one it is without the train, and two trains differ.
  const std::string stochastic = "{type: stochastic, intensity_N2ps: 0.5}";
  DisturbanceSet alone = parse("disturbances: [" + stochastic + "]");
  DisturbanceSet beside = parse("disturbances: [" + stochastic +
                                ", {type: pulse_train, rate_per_s: 3, amplitude_N: 1}, {type: pulse_train, rate_per_s: 3, "
                                "amplitude_N: 1}]");
  alone.prepare(5, 20.0);
  beside.prepare(5, 20.0);
  EXPECT_EQ(beside.items()[0].slopes_Nps, alone.items()[0].slopes_Nps);
  EXPECT_NE(beside.items()[1].pulse_start_s, beside.items()[2].pulse_start_s);
}

TEST(Disturbance, PulseTrainCountsAmplitudesAndWidthsAreThoseOfItsDefinition) {
  // Over 2000 s at 3 per s a Poisson count has mean 6000 and standard deviation sqrt(6000) = 77.5.
  const double rate = 3.0, span = 2000.0, mean = rate * span;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    DisturbanceSet d = parse(kTrain);
    d.prepare(seed, 5000.0);  // the run is longer: end_s bounds the span
    const Disturbance& p = d.items()[0];
    const double n = static_cast<double>(p.pulse_start_s.size());
    EXPECT_NEAR(n, mean, 5.0 * std::sqrt(mean)) << "seed " << seed;
    EXPECT_TRUE(std::is_sorted(p.pulse_start_s.begin(), p.pulse_start_s.end()));
    EXPECT_GE(p.pulse_start_s.front(), 1.0);
    EXPECT_LT(p.pulse_start_s.back(), 2001.0);
    std::size_t negative = 0;
    double magnitude_sum = 0.0, width_sum = 0.0;
    for (std::size_t k = 0; k < p.pulse_start_s.size(); ++k) {
      const double a = std::abs(p.pulse_amplitude_N[k]), w = p.pulse_width_s[k];
      ASSERT_GE(a, 0.5) << k;
      ASSERT_LE(a, 2.5) << k;
      ASSERT_GE(w, 0.02) << k;
      ASSERT_LE(w, 0.3) << k;
      negative += p.pulse_amplitude_N[k] < 0.0;
      magnitude_sum += a;
      width_sum += w;
    }
    // Uniform magnitudes and widths: means at the middle of their ranges (std of a mean: range / sqrt(12 n)); fair signs.
    EXPECT_NEAR(magnitude_sum / n, 1.5, 5.0 * 2.0 / std::sqrt(12.0 * n));
    EXPECT_NEAR(width_sum / n, 0.16, 5.0 * 0.28 / std::sqrt(12.0 * n));
    EXPECT_NEAR(static_cast<double>(negative), n / 2.0, 5.0 * std::sqrt(n / 4.0));
  }
  // Without end_s the run's end bounds the span; with the default minimum 0 the amplitudes fill [-amplitude_N, amplitude_N].
  DisturbanceSet d = parse("disturbances: [{type: pulse_train, rate_per_s: 10, amplitude_N: 3}]");
  d.prepare(9, 400.0);
  const Disturbance& p = d.items()[0];
  EXPECT_NEAR(static_cast<double>(p.pulse_start_s.size()), 4000.0, 5.0 * std::sqrt(4000.0));
  EXPECT_LT(p.pulse_start_s.back(), 400.0);
  EXPECT_EQ(p.width_min_s, 0.05);
  EXPECT_EQ(p.width_max_s, 0.2);
  EXPECT_LT(*std::min_element(p.pulse_amplitude_N.begin(), p.pulse_amplitude_N.end()), -2.9);
  EXPECT_GT(*std::max_element(p.pulse_amplitude_N.begin(), p.pulse_amplitude_N.end()), 2.9);
  EXPECT_LT(*std::min_element(p.pulse_amplitude_N.begin(), p.pulse_amplitude_N.end(),
                              [](double x, double y) { return std::abs(x) < std::abs(y); }),
            0.01);
}

TEST(Disturbance, PulseTrainForceIsTheSumOfThePulsesActiveAtT) {
  // Dense and long pulses, so that many overlap, beside a step (the terms still add).
  DisturbanceSet d = parse(
      "disturbances: [{type: step, start_s: 0, amplitude_N: 0.25},"
      " {type: pulse_train, start_s: 0.5, end_s: 30, rate_per_s: 8, amplitude_N: 2, width_min_s: 0.1, width_max_s: 0.9}]");
  d.prepare(17, 40.0);
  const Disturbance& p = d.items()[1];
  std::size_t most_active = 0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> when(0.0, 40.0);
  std::vector<double> times;
  for (int i = 0; i < 20000; ++i) times.push_back(when(rng));
  // The edges of pulses, where the half-open interval [start, start + width) decides.
  for (std::size_t k = 0; k < 200; ++k) {
    times.push_back(p.pulse_start_s[k]);
    times.push_back(std::nextafter(p.pulse_start_s[k], 0.0));
    times.push_back(p.pulse_start_s[k] + p.pulse_width_s[k]);
    times.push_back(std::nextafter(p.pulse_start_s[k] + p.pulse_width_s[k], 0.0));
  }
  for (const double t : times) {
    double expected = 0.25;
    std::size_t active = 0;
    for (std::size_t k = 0; k < p.pulse_start_s.size(); ++k)
      if (t >= p.pulse_start_s[k] && t < p.pulse_start_s[k] + p.pulse_width_s[k]) {
        expected += p.pulse_amplitude_N[k];
        ++active;
      }
    most_active = std::max(most_active, active);
    if (active == 0)
      ASSERT_EQ(d.force_N(t), expected) << "t = " << t << ": no pulse, exactly the step";
    else
      ASSERT_NEAR(d.force_N(t), expected, 1e-12) << "t = " << t << " (" << active << " active; summed in another order)";
  }
  EXPECT_GE(most_active, 4u) << "pulses overlapped";
  EXPECT_EQ(d.force_N(0.49), 0.25) << "nothing before start_s";
  EXPECT_DOUBLE_EQ(d.onset_s(), 0.0);
  DisturbanceSet empty_span = parse("disturbances: [{type: pulse_train, start_s: 5, rate_per_s: 8, amplitude_N: 2}]");
  empty_span.prepare(1, 4.0);  // the run ends before the train starts
  EXPECT_TRUE(empty_span.items()[0].pulse_start_s.empty());
  EXPECT_EQ(empty_span.force_N(4.5), 0.0);
}

TEST(Disturbance, PulseTrainDescribesItselfAndRefusesBadKeysAndTooManyPulses) {
  EXPECT_EQ(parse("disturbances: [{type: pulse_train, start_s: 1, rate_per_s: 2, amplitude_N: 3}]").describe(),
            "random pulses (2 per s, up to 3 N, 0.05-0.2 s) from t = 1 s");
  EXPECT_EQ(parse("disturbances: [{type: pulse_train, start_s: 0, end_s: 5, rate_per_s: 0.5, amplitude_N: 3,"
                  " amplitude_min_N: 1, width_min_s: 0.1, width_max_s: 0.1}]")
                .describe(),
            "random pulses (0.5 per s, 1-3 N, 0.1 s) from t = 0 s to 5 s");
  const std::string head = "disturbances: [{type: pulse_train, ";
  EXPECT_NE(parse_error(head + "amplitude_N: 1}]").find("disturbances[0].rate_per_s: expected"), std::string::npos);
  EXPECT_NE(parse_error(head + "rate_per_s: 1}]").find("disturbances[0].amplitude_N: expected"), std::string::npos);
  EXPECT_NE(parse_error(head + "rate_per_s: 0, amplitude_N: 1}]").find("rate_per_s: expected a number > 0"), std::string::npos)
      << parse_error(head + "rate_per_s: 0, amplitude_N: 1}]");
  EXPECT_NE(parse_error(head + "rate_per_s: 1, amplitude_N: 0}]").find("amplitude_N: expected"), std::string::npos);
  EXPECT_NE(parse_error(head + "rate_per_s: 1, amplitude_N: 1, amplitude_min_N: 2}]")
                .find("amplitude_min_N: expected at most amplitude_N = 1 N, got '2'"),
            std::string::npos);
  EXPECT_NE(parse_error(head + "rate_per_s: 1, amplitude_N: 1, width_min_s: 0.3, width_max_s: 0.2}]")
                .find("width_max_s: expected at least width_min_s = 0.3 s"),
            std::string::npos);
  EXPECT_NE(parse_error(head + "rate_per_s: 1, amplitude_N: 1, width_min_s: 0}]").find("width_min_s: expected"),
            std::string::npos);
  EXPECT_NE(parse_error(head + "rate_per_s: 1, amplitude_N: 1, start_s: 3, end_s: 2}]").find("end_s: expected a time after"),
            std::string::npos);
  EXPECT_NE(parse_error(head + "rate_per_s: .inf, amplitude_N: 1}]").find("rate_per_s: expected"), std::string::npos);
  // Memory is bounded at load: over 100000 pulses on average is refused with one line naming the key and the numbers.
  const std::string many = parse_error(head + "rate_per_s: 30, amplitude_N: 1}]", 3600.0);
  EXPECT_EQ(many,
            "d.yaml:1: disturbances[0].rate_per_s: expected at most 100000 pulses on average over the train, rate_per_s x "
            "(min(end_s, duration_s) - start_s) = 30 x 3600 s = 108000 (lower rate_per_s or shorten the span), got '30'");
  EXPECT_EQ(many.find('\n'), std::string::npos);
  EXPECT_EQ(parse_error(head + "rate_per_s: 30, amplitude_N: 1, end_s: 3000}]", 3600.0), "") << "end_s bounds the span";
  EXPECT_EQ(parse_error(head + "rate_per_s: 30, amplitude_N: 1}]", 3000.0), "") << "so does the run";
}
