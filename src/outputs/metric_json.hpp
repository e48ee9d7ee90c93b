#pragma once
// A metric's value (src/sim/metric_descriptors.hpp) as JSON: null, a flag, a number (null when not finite, JSON has
// no NaN) or a text.
#include <nlohmann/json.hpp>

#include <cmath>
#include <variant>

#include "sim/metric_descriptors.hpp"

namespace ipbench::outputs {

inline nlohmann::json metric_json(const sim::MetricValue& v) {
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const double* d = std::get_if<double>(&v)) return std::isfinite(*d) ? nlohmann::json(*d) : nlohmann::json(nullptr);
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  return nullptr;
}

/// The value of metric `id` of a run, as JSON.
inline nlohmann::json metric_json(const sim::RunResult& r, sim::MetricId id) { return metric_json(sim::metric(id).value(r)); }

}  // namespace ipbench::outputs
