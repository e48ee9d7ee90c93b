#include "sim/disturbance.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <random>

#include "sim/scenario.hpp"

namespace ipbench::sim {

DisturbanceSet DisturbanceSet::parse(std::vector<ConfigBlock> items) {
  DisturbanceSet set;
  const double inf = std::numeric_limits<double>::infinity();
  // Optional keys per type (`disturbance:` of scenario_defaults.yaml). Only end_s may be .inf (the run's end):
  // an infinite or NaN amplitude, intensity, duration or time would poison the whole trace.
  YAML::Node by_type = scenario_defaults()["disturbance"];
  const Range finite = Range::any_finite(), time = Range::non_negative().finite();
  const Range positive = Range::positive().finite();
  for (auto& b : items) {
    Disturbance d;
    const std::string type = b.get_string("type", {"pulse", "impulse", "step", "sine", "stochastic"});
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
    } else {
      d.type = DisturbanceType::stochastic;
      d.start_s = b.get_double("start_s", time);
      d.end_s = b.get_double("end_s", Range::non_negative().allowing_infinity());
      d.intensity_N2ps = b.get_double("intensity_N2ps", positive);
      d.sample_time_s = b.get_double("sample_time_s", positive);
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
    }
  }
  return out;
}

}  // namespace ipbench::sim
