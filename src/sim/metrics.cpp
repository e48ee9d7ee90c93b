#include "sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ipbench::sim {

Metrics compute_metrics(const TraceView& tr, double onset_s, double x_ref_m, const MetricOptions& opt) {
  Metrics m;
  if (tr.n == 0) return m;
  size_t first = 0;
  while (first < tr.n && tr.t[first] < onset_s - 1e-12) ++first;
  double prev_u = tr.u[0];
  for (size_t k = 0; k < tr.n; ++k) {
    m.max_abs_theta_rad = std::max(m.max_abs_theta_rad, std::abs(tr.theta[k]));
    m.max_abs_x_m = std::max(m.max_abs_x_m, std::abs(tr.x[k]));
    m.max_abs_u = std::max(m.max_abs_u, std::abs(tr.u[k]));
    m.control_energy += tr.u[k] * tr.u[k] * tr.dt_s;
    m.total_variation_u += std::abs(tr.u[k] - prev_u);
    prev_u = tr.u[k];
  }
  double peak = 0.0;
  for (size_t k = first; k < tr.n; ++k) peak = std::max(peak, std::abs(tr.theta[k]));
  m.settling_band_rad = std::max(opt.band_fraction * peak, opt.band_floor_rad);
  // Side of the first excursion: the sign of theta when it first leaves the band (else at the peak).
  double side = 0.0;
  for (size_t k = first; k < tr.n && side == 0.0; ++k)
    if (std::abs(tr.theta[k]) > m.settling_band_rad) side = tr.theta[k] > 0 ? 1.0 : -1.0;
  if (side == 0.0) {
    for (size_t k = first; k < tr.n; ++k)
      if (std::abs(tr.theta[k]) == peak) {
        side = tr.theta[k] >= 0 ? 1.0 : -1.0;
        break;
      }
  }
  for (size_t k = first; k < tr.n; ++k) {
    m.overshoot_rad = std::max(m.overshoot_rad, side * tr.theta[k]);
    m.undershoot_rad = std::max(m.undershoot_rad, -side * tr.theta[k]);
  }
  // Settling: the last sample outside the band; settled if that is at least one steady window before the end.
  const double t_end = tr.t[tr.n - 1] + tr.dt_s;
  size_t last_out = std::numeric_limits<size_t>::max();
  for (size_t k = tr.n; k-- > first;)
    if (std::abs(tr.theta[k]) > m.settling_band_rad) {
      last_out = k;
      break;
    }
  const double settle_at = last_out == std::numeric_limits<size_t>::max() ? onset_s : tr.t[last_out] + tr.dt_s;
  m.last_band_exit_s = std::max(0.0, settle_at - onset_s);
  m.settled = settle_at <= t_end - opt.steady_window_s + 1e-12;
  m.settling_time_s = m.settled ? std::max(0.0, settle_at - onset_s) : std::numeric_limits<double>::quiet_NaN();
  // Steady-state error over the last window.
  double sum_theta = 0.0, sum_x = 0.0;
  size_t count = 0;
  for (size_t k = 0; k < tr.n; ++k)
    if (tr.t[k] >= t_end - opt.steady_window_s - 1e-12) {
      sum_theta += std::abs(tr.theta[k]);
      sum_x += std::abs(tr.x[k] - (tr.x_ref ? tr.x_ref[k] : x_ref_m));
      ++count;
    }
  if (count > 0) {
    m.steady_state_error_rad = sum_theta / static_cast<double>(count);
    m.steady_state_error_x_m = sum_x / static_cast<double>(count);
  }
  return m;
}

double median_in_place(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lo + hi);
}

}  // namespace ipbench::sim
