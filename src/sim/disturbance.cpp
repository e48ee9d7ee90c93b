#include "sim/disturbance.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "sim/scenario.hpp"

namespace ipbench::sim {

namespace {

// Mixed into the run's seed for the pulse trains' streams (as kJitterSeedMix is for the input-delay jitter in
// simulation.cpp), so the sensor noise, the jitter and the stochastic forces stay what they were without a train.
constexpr std::uint64_t kPulseTrainSeedMix = 0xbb67ae8584caa73bULL;

// A hard stop for prepare(): twice the most a train may expect (kMaxExpectedPulses), hundreds of standard deviations
// of a Poisson count above it, so it never binds on an accepted scenario; it only bounds memory where no duration was
// known at parse (DisturbanceSet::parse without one).
constexpr std::size_t kPulseCap = static_cast<std::size_t>(2 * kMaxExpectedPulses);

// Uniform in [0, 1) from the top 53 bits of one mt19937_64 draw: spelled out (std::uniform_real_distribution's
// algorithm is the library's), so a train is the same with any standard library.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

DisturbanceSet DisturbanceSet::parse(std::vector<ConfigBlock> items, double duration_s) {
  DisturbanceSet set;
  const double inf = std::numeric_limits<double>::infinity();
  // Optional keys per type (`disturbance:` of scenario_defaults.yaml). Only end_s may be .inf (the run's end):
  // an infinite or NaN amplitude, intensity, duration or time would poison the whole trace.
  YAML::Node by_type = scenario_defaults()["disturbance"];
  const Range finite = Range::any_finite(), time = Range::non_negative().finite();
  const Range positive = Range::positive().finite();
  int pulse_trains = 0;
  for (auto& b : items) {
    Disturbance d;
    const std::string type = b.get_string("type", {"pulse", "impulse", "step", "sine", "stochastic", "pulse_train"});
    b.use_defaults(by_type[type], scenario_defaults_source());
    if (type == "pulse") {
      d.type = DisturbanceType::pulse;
      d.start_s = b.get_double("start_s", time);
      d.end_s = d.start_s + b.get_double("duration_s", positive);
      d.amplitude_N = b.get_double("amplitude_N", finite);
    } else if (type == "impulse") {
      d.type = DisturbanceType::impulse;
      d.start_s = b.get_double("time_s", time);
      d.end_s = d.start_s;
      d.impulse_Ns = b.get_double("impulse_Ns", finite);
    } else if (type == "step") {
      d.type = DisturbanceType::step;
      d.start_s = b.get_double("start_s", time);
      d.end_s = inf;
      d.amplitude_N = b.get_double("amplitude_N", finite);
    } else if (type == "sine") {
      d.type = DisturbanceType::sine;
      d.start_s = b.get_double("start_s", time);
      d.end_s = b.get_double("end_s", Range::non_negative().allowing_infinity());
      d.amplitude_N = b.get_double("amplitude_N", finite);
      d.frequency_Hz = b.get_double("frequency_Hz", positive);
      d.phase_rad = b.get_double("phase_rad", finite);
    } else if (type == "stochastic") {
      d.type = DisturbanceType::stochastic;
      d.start_s = b.get_double("start_s", time);
      d.end_s = b.get_double("end_s", Range::non_negative().allowing_infinity());
      d.intensity_N2ps = b.get_double("intensity_N2ps", positive);
      d.sample_time_s = b.get_double("sample_time_s", positive);
    } else {
      d.type = DisturbanceType::pulse_train;
      d.start_s = b.get_double("start_s", time);
      d.end_s = b.get_double("end_s", Range::non_negative().allowing_infinity());
      d.rate_per_s = b.get_double("rate_per_s", positive);
      d.amplitude_N = b.get_double("amplitude_N", positive);
      d.amplitude_min_N = b.get_double("amplitude_min_N", time);
      if (d.amplitude_min_N > d.amplitude_N) b.fail("amplitude_min_N", fmt::format("at most amplitude_N = {:g} N", d.amplitude_N));
      d.width_min_s = b.get_double("width_min_s", positive);
      d.width_max_s = b.get_double("width_max_s", positive);
      if (d.width_max_s < d.width_min_s) b.fail("width_max_s", fmt::format("at least width_min_s = {:g} s", d.width_min_s));
      d.stream = pulse_trains++;
      // The pulses are kept in memory for the run (prepare()): their expected number is bounded at load, in
      // milliseconds, as the trace's memory is, rather than found out as an allocation of gigabytes.
      const double span = std::min(d.end_s, duration_s) - d.start_s;
      if (span > 0.0 && std::isfinite(span) && d.rate_per_s * span > kMaxExpectedPulses)
        b.fail("rate_per_s",
               fmt::format("at most {:g} pulses on average over the train, rate_per_s x (min(end_s, duration_s) - start_s) "
                           "= {:g} x {:g} s = {:g} (lower rate_per_s or shorten the span)",
                           kMaxExpectedPulses, d.rate_per_s, span, d.rate_per_s * span));
    }
    if (d.end_s < d.start_s) b.fail("end_s", "a time after start_s");
    b.finish();
    set.items_.push_back(std::move(d));
  }
  return set;
}

void DisturbanceSet::prepare(std::uint64_t seed, double duration_s) {
  for (size_t i = 0; i < items_.size(); ++i) {
    Disturbance& d = items_[i];
    if (d.type == DisturbanceType::pulse_train) {
      // Poisson arrivals on [start_s, min(end_s, duration_s)): exponential gaps of mean 1 / rate_per_s, then per
      // pulse its magnitude, its sign and its width, drawn in that order from the train's own stream (the seed,
      // kPulseTrainSeedMix and which train it is). Drawn one pulse after the other, so a longer run has the same
      // pulses at the start, and every controller of a seed meets the same train.
      std::mt19937_64 rng(seed ^ kPulseTrainSeedMix ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(d.stream + 1)));
      const double end = std::min(d.end_s, duration_s);
      d.pulse_start_s.clear();
      d.pulse_width_s.clear();
      d.pulse_amplitude_N.clear();
      double t = d.start_s;
      while (d.pulse_start_s.size() < kPulseCap) {
        t += -std::log1p(-uniform01(rng)) / d.rate_per_s;  // inverse CDF of the exponential; 1 - u is in (0, 1]
        if (!(t < end)) break;
        const double magnitude = d.amplitude_min_N + (d.amplitude_N - d.amplitude_min_N) * uniform01(rng);
        const double sign = (rng() >> 63) != 0 ? -1.0 : 1.0;
        const double width = d.width_min_s + (d.width_max_s - d.width_min_s) * uniform01(rng);
        d.pulse_start_s.push_back(t);
        d.pulse_width_s.push_back(width);
        d.pulse_amplitude_N.push_back(sign * magnitude);
      }
      continue;
    }
    if (d.type != DisturbanceType::stochastic) continue;
    // One stream per term, derived from the scenario seed, so adding a term does not reshuffle the others.
    std::mt19937_64 rng(seed ^ (0x9E3779B97F4A7C15ULL * (i + 1)));
    std::normal_distribution<double> white(0.0, std::sqrt(d.intensity_N2ps / d.sample_time_s));
    const double end = std::min(d.end_s, duration_s);
    const size_t knots = end > d.start_s ? static_cast<size_t>(std::ceil((end - d.start_s) / d.sample_time_s)) + 1 : 1;
    d.knots_F_N.assign(knots + 1, 0.0);
    d.slopes_Nps.assign(knots, 0.0);
    for (size_t k = 0; k < knots; ++k) {
      d.slopes_Nps[k] = white(rng);
      d.knots_F_N[k + 1] = d.knots_F_N[k] + d.slopes_Nps[k] * d.sample_time_s;
    }
  }
}

double DisturbanceSet::force_N(double t) const noexcept {
  double f = 0.0;
  for (const Disturbance& d : items_) {
    switch (d.type) {
      case DisturbanceType::pulse:
        if (t >= d.start_s && t < d.end_s) f += d.amplitude_N;
        break;
      case DisturbanceType::step:
        if (t >= d.start_s) f += d.amplitude_N;
        break;
      case DisturbanceType::sine:
        if (t >= d.start_s && t < d.end_s)
          f += d.amplitude_N * std::sin(2.0 * M_PI * d.frequency_Hz * (t - d.start_s) + d.phase_rad);
        break;
      case DisturbanceType::stochastic: {
        if (t < d.start_s || d.slopes_Nps.empty()) break;
        // After end_s the force keeps the value it reached (the integrator stops being driven).
        const double tau = std::min(t, d.end_s) - d.start_s;
        size_t k = static_cast<size_t>(tau / d.sample_time_s);
        if (k >= d.slopes_Nps.size()) k = d.slopes_Nps.size() - 1;
        f += d.knots_F_N[k] + d.slopes_Nps[k] * (tau - static_cast<double>(k) * d.sample_time_s);
        break;
      }
      case DisturbanceType::pulse_train: {
        // Pulses start in order and none lasts longer than width_max_s: only those starting in (t - width_max_s, t]
        // can be active, found by bisection (no allocation), then summed where overlapping. Written as
        // start + width_max_s > t, the same rounding as the activity test, so no active pulse is cut off early.
        const auto first_after = static_cast<std::size_t>(
            std::upper_bound(d.pulse_start_s.begin(), d.pulse_start_s.end(), t) - d.pulse_start_s.begin());
        for (std::size_t k = first_after; k-- > 0 && d.pulse_start_s[k] + d.width_max_s > t;)
          if (t < d.pulse_start_s[k] + d.pulse_width_s[k]) f += d.pulse_amplitude_N[k];
        break;
      }
      case DisturbanceType::impulse:
        break;
    }
  }
  return f;
}

double DisturbanceSet::impulse_Ns(double t0, double t1) const noexcept {
  double j = 0.0;
  for (const Disturbance& d : items_)
    if (d.type == DisturbanceType::impulse && d.start_s >= t0 && d.start_s < t1) j += d.impulse_Ns;
  return j;
}

double DisturbanceSet::onset_s() const noexcept {
  double t = std::numeric_limits<double>::infinity();
  for (const Disturbance& d : items_) t = std::min(t, d.start_s);
  return std::isfinite(t) ? t : 0.0;
}

std::string DisturbanceSet::describe() const {
  if (items_.empty()) return "no disturbance";
  std::string out;
  for (const Disturbance& d : items_) {
    if (!out.empty()) out += "; ";
    switch (d.type) {
      case DisturbanceType::pulse:
        out += fmt::format("{:g} N rectangular pulse on the cart for {:g} s from t = {:g} s", d.amplitude_N,
                           d.end_s - d.start_s, d.start_s);
        break;
      case DisturbanceType::impulse:
        out += fmt::format("ideal impulse of {:g} N s on the cart at t = {:g} s", d.impulse_Ns, d.start_s);
        break;
      case DisturbanceType::step:
        out += fmt::format("{:g} N step from t = {:g} s", d.amplitude_N, d.start_s);
        break;
      case DisturbanceType::sine:
        out += fmt::format("{:g} N sine at {:g} Hz from t = {:g} s", d.amplitude_N, d.frequency_Hz, d.start_s);
        break;
      case DisturbanceType::stochastic:
        out += fmt::format(
            "stochastic F = integral of band-limited white noise (PSD {:g} N^2/s, held {:g} s) from t = {:g} s",
            d.intensity_N2ps, d.sample_time_s, d.start_s);
        break;
      case DisturbanceType::pulse_train: {
        const std::string magnitude = d.amplitude_min_N > 0.0 ? fmt::format("{:g}-{:g} N", d.amplitude_min_N, d.amplitude_N)
                                                              : fmt::format("up to {:g} N", d.amplitude_N);
        const std::string width = d.width_min_s == d.width_max_s ? fmt::format("{:g} s", d.width_min_s)
                                                                 : fmt::format("{:g}-{:g} s", d.width_min_s, d.width_max_s);
        out += fmt::format("random pulses ({:g} per s, {}, {}) from t = {:g} s", d.rate_per_s, magnitude, width, d.start_s);
        if (std::isfinite(d.end_s)) out += fmt::format(" to {:g} s", d.end_s);
        break;
      }
    }
  }
  return out;
}

}  // namespace ipbench::sim
