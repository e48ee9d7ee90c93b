#include "sim/metric_descriptors.hpp"

#include <array>
#include <cmath>

namespace ipbench::sim {

namespace {

MetricValue number(double v) { return std::isfinite(v) ? MetricValue(v) : MetricValue(); }
bool run_failed(const RunResult& r) { return r.failure != FailureReason::none; }

constexpr Better lower = Better::lower, higher = Better::higher, none = Better::none;

// clang-format off
constexpr std::array<MetricDescriptor, 16> kMetrics{{
    {MetricId::max_abs_theta_rad, "max_abs_theta_rad", "rad", "peak abs(theta)", "peak abs(theta)",
     "largest abs(theta) over the whole run", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.max_abs_theta_rad); }},
    {MetricId::settling_time_s, "settling_time_s", "s", "settling time", "settling",
     "from the disturbance onset (earliest start of any disturbance term) to the end of the last physics step on "
     "which abs(theta) was outside the band; null when not settled", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.settling_time_s); }},
    {MetricId::settled, "settled", "", "settled", "settled",
     "the last exit from the band is at least steady_window_s (default 1 s) before the end of the run", higher, true, true,
     [](const RunResult& r) { return MetricValue(r.metrics.settled); }},
    {MetricId::settling_band_rad, "settling_band_rad", "rad", "settling band", "band",
     "max(band_fraction x peak abs(theta) after the onset, band_floor_rad); defaults 2 % and 0.002 rad", none, true, true,
     [](const RunResult& r) { return number(r.metrics.settling_band_rad); }},
    {MetricId::overshoot_rad, "overshoot_rad", "rad", "overshoot peak", "overshoot",
     "largest abs(theta) on the side of the first excursion", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.overshoot_rad); }},
    {MetricId::undershoot_rad, "undershoot_rad", "rad", "undershoot peak", "undershoot",
     "largest abs(theta) on the other side", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.undershoot_rad); }},
    {MetricId::steady_state_error_rad, "steady_state_error_rad", "rad", "steady-state error", "steady-state error",
     "mean abs(theta) over the last steady_window_s", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.steady_state_error_rad); }},
    {MetricId::steady_state_error_x_m, "steady_state_error_x_m", "m", "steady-state cart error", "steady-state x error",
     "mean abs(x - r(t)) over the last steady_window_s, r the scenario's reference at each sample", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.steady_state_error_x_m); }},
    {MetricId::max_abs_x_m, "max_abs_x_m", "m", "peak abs(x)", "max abs(x)",
     "largest abs(x) over the whole run", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.max_abs_x_m); }},
    {MetricId::max_abs_u, "max_abs_u", "N", "peak abs(u)", "max abs(u)",
     "largest abs(u) over the whole run, u as applied (after saturation)", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.max_abs_u); }, 1},
    {MetricId::control_energy, "control_energy", "N^2 s", "control effort, integral of u^2", "energy",
     "integral of u^2 over the run", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.control_energy); }, 2},
    {MetricId::total_variation_u, "total_variation_u", "N", "total variation of u", "total variation of u",
     "sum of abs(u[k] - u[k-1]) over physics steps: chattering", lower, true, true,
     [](const RunResult& r) { return number(r.metrics.total_variation_u); }, 1},
    {MetricId::failed, "failed", "", "failed", "failed",
     "the run ended early (see Failure below)", none, false, true,
     [](const RunResult& r) { return MetricValue(run_failed(r)); }},
    {MetricId::failure_reason, "failure_reason", "", "failure reason", "reason",
     "why the run ended early (see Failure below); empty when it did not", none, false, true,
     [](const RunResult& r) { return MetricValue(std::string(failure_reason_name(r.failure))); }},
    {MetricId::failure_time_s, "failure_time_s", "s", "failure time", "failed at",
     "when the run ended early; null when it did not", none, false, true,
     [](const RunResult& r) { return run_failed(r) ? number(r.failure_time_s) : MetricValue(); }},
    {MetricId::failure_detail, "failure_detail", "", "failure detail", "detail",
     "one line with the values behind the reason; null when the run did not fail", none, false, false,
     [](const RunResult& r) { return run_failed(r) ? MetricValue(r.failure_detail) : MetricValue(); }},
}};
// clang-format on

constexpr bool in_id_order() {
  for (std::size_t i = 0; i < kMetrics.size(); ++i)
    if (static_cast<std::size_t>(kMetrics[i].id) != i) return false;
  return true;
}
static_assert(in_id_order(), "kMetrics must list the metrics in MetricId order");
static_assert(kMetrics.size() == static_cast<std::size_t>(MetricId::failure_detail) + 1, "a MetricId without an entry");

}  // namespace

std::span<const MetricDescriptor> metric_descriptors() { return kMetrics; }

const MetricDescriptor& metric(MetricId id) { return kMetrics[static_cast<std::size_t>(id)]; }

const MetricDescriptor* find_metric(std::string_view name) {
  for (const auto& d : kMetrics)
    if (d.name == name) return &d;
  return nullptr;
}

std::string metric_unit(const MetricDescriptor& d, std::string_view input_unit) {
  if (d.input_power == 1) return std::string(input_unit);
  if (d.input_power == 2) return std::string(input_unit) + "^2 s";
  return std::string(d.unit);
}

std::string metric_heading(const MetricDescriptor& d, std::string_view input_unit) {
  std::string h(d.heading);
  const std::string unit = metric_unit(d, input_unit);
  if (!unit.empty()) h += " [" + unit + "]";
  return h;
}

}  // namespace ipbench::sim
