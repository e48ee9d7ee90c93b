#pragma once
// Response metrics for a response that starts and ends at zero (docs/metrics.md), on the true state.
#include <cstddef>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace ipbench::sim {

struct Metrics {
  bool settled = false;                ///< inside the band from settling_time_s on and for the last steady window
  double settling_time_s = 0.0;        ///< from the disturbance onset to the last exit from the band (NaN if not settled)
  double settling_band_rad = 0.0;      ///< max(band_fraction * peak |theta|, band_floor_rad)
  /// From the onset to the end of the last step outside the band [s], defined also when not settled (then at least
  /// duration - onset - steady window): the tuner's settling objective, which must order unsettled runs too.
  double last_band_exit_s = 0.0;
  double overshoot_rad = 0.0;          ///< largest |theta| on the side of the first excursion after the onset
  double undershoot_rad = 0.0;         ///< largest |theta| on the other side
  double steady_state_error_rad = 0.0; ///< mean |theta| over the last steady window
  double steady_state_error_x_m = 0.0; ///< mean |x - r(t)| over the last steady window
  double max_abs_theta_rad = 0.0;
  double max_abs_x_m = 0.0;
  double max_abs_u = 0.0;
  double control_energy = 0.0;     ///< integral of u^2 dt (u as applied, held over each step)
  double total_variation_u = 0.0;    ///< sum |u[k] - u[k-1]| over control updates (chattering)
  double step_cost_ns = 0.0;           ///< median wall time of one controller compute() call
};

/// Samples of a run at the physics rate: t[k] is the time at the start of step k, the state the state there,
/// u and F the forces held during the step.
struct TraceView {
  const double* t;
  const double* x;
  const double* theta;
  const double* u;
  std::size_t n;
  double dt_s;
  const double* x_ref = nullptr;  ///< r(t[k]) per sample; null: the constant x_ref_m of compute_metrics
};

/// Computes the metrics of a trace (step_cost_ns is left at 0; the runner fills it).
Metrics compute_metrics(const TraceView& trace, double onset_s, double x_ref_m, const MetricOptions& options);

/// Median of the values (reorders them); 0 for none.
double median_in_place(std::vector<double>& values);

}  // namespace ipbench::sim
