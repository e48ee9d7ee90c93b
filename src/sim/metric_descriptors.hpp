#pragma once
// The per-run metrics, described once: name (metrics.json key, runs.csv column), unit, labels, a one-line meaning,
// which way is better and how to read the value from a run. metrics.json, sweeps' runs.csv, the report site, tune's
// test episodes, Table 4's one-metric rows and docs/metrics.md (checked by tests/sim/test_metric_descriptors.cpp)
// all come from this table: adding a metric is a field of Metrics, an entry here and a MetricId.
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "sim/simulation.hpp"

namespace ipbench::sim {

/// Which value of a metric is the better one; `none` where no order is right.
enum class Better { none, lower, higher };

/// A metric's value in one run: null (no value: not settled, not failed, not finite), a flag, a number or a text.
using MetricValue = std::variant<std::monostate, bool, double, std::string>;

/// The metrics in table order (the order of runs.csv's columns).
enum class MetricId {
  max_abs_theta_rad,
  settling_time_s,
  settled,
  settling_band_rad,
  overshoot_rad,
  undershoot_rad,
  steady_state_error_rad,
  steady_state_error_x_m,
  max_abs_x_m,
  max_abs_u,
  control_energy,
  total_variation_u,
  failed,
  failure_reason,
  failure_time_s,
  failure_detail,
};

struct MetricDescriptor {
  MetricId id;
  std::string_view name;     ///< key in metrics.json, column of runs.csv
  std::string_view unit;     ///< "" for flags, texts and pure numbers
  std::string_view label;    ///< a few words, e.g. Table 4's row label ("settling time")
  std::string_view heading;  ///< a word or two for a table column, shown with " [unit]" ("settling")
  std::string_view meaning;  ///< one line, as docs/metrics.md prints it
  Better better;
  bool from_trace;  ///< computed from the trace (sim::Metrics): a run without a trace has no value
  bool tabular;     ///< a column of runs.csv (false: free text, kept to metrics.json)
  MetricValue (*value)(const RunResult&);  ///< the run's value; null where the metric has none
  /// u's unit to this power is the metric's unit (1: abs(u), N or V; 2: u^2 s); 0: `unit` as written. `unit` then
  /// holds the force-driven plant's (N, N^2 s): metric_unit() writes the plant's own.
  int input_power = 0;
};

/// Every metric, in MetricId order.
std::span<const MetricDescriptor> metric_descriptors();
/// The descriptor of one metric.
const MetricDescriptor& metric(MetricId id);
/// The descriptor named `name`, or null.
const MetricDescriptor* find_metric(std::string_view name);

/// The metric's unit on a plant whose input u is in `input_unit` (plant.input_unit: "N", or "V" on a motor-driven
/// one): "V^2 s" for control_energy there.
std::string metric_unit(const MetricDescriptor& d, std::string_view input_unit = "N");

/// `heading` with its unit in brackets ("settling [s]"; "failed" for a metric without a unit).
std::string metric_heading(const MetricDescriptor& d, std::string_view input_unit = "N");

}  // namespace ipbench::sim
