#pragma once
// The closed loop: MuJoCo plant + disturbance + seeded sensor noise + controller, with zero-order hold of u
// between control ticks, and what sits between controller and plant (measurement delay, quantization, input and
// computation delay with seeded jitter, actuator lag: docs/plants.md). All buffers are allocated at construction;
// step() allocates nothing.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "api/controller.hpp"
#include "plant/cartpole_plant.hpp"
#include "sim/metrics.hpp"
#include "sim/run_watch.hpp"
#include "sim/scenario.hpp"

namespace ipbench::sim {

/// Rows of a run's in-memory trace: one per physics step, llround(duration_s / plant.timestep_s) (the trace is kept at
/// the physics rate whatever output.trace_period_s is; that key only thins trace.csv). Saturates instead of
/// overflowing for a duration that is not finite.
std::size_t run_steps(double duration_s, double timestep_s);
/// Columns of the trace: t, x, x_dot, theta, theta_dot, u, F, y_<output>..., x_ref.
inline std::size_t trace_columns(std::size_t outputs) { return 8 + outputs; }
/// Whether a scenario's trace ends with a u_cmd column (the u the controller computed, saturated, before the input
/// and computation delay and the actuator lag; `u` is the one the plant got): only when the two can differ, i.e. u
/// is delayed (InputChain::delayed()) or lagged (InputChain::lagged()).
inline bool has_u_cmd_column(const Scenario& s) { return s.input_chain.delayed() || s.input_chain.lagged(); }
/// Columns of a scenario's trace: trace_columns(outputs), + 1 for u_cmd when has_u_cmd_column.
inline std::size_t trace_columns(const Scenario& s) {
  return trace_columns(s.sensors.outputs.size()) + (has_u_cmd_column(s) ? 1 : 0);
}
/// The buffers of the signal chain between controller and plant [bytes] (0 with every key at its default): the
/// true-state history for the measurement delays and the queue of computed inputs for the input delay.
std::size_t chain_memory_bytes(const Scenario& s);
/// The memory the harness takes for one run of `steps` rows and `columns` columns [bytes]: the one formula that both
/// the check at scenario load (control.trace_memory_MiB) and the worker's grant (grant_run_memory) use. Three copies
/// of every row, each with six doubles more (the trace the loop fills, the RunResult::data that finish() copies it
/// to, and the bytes it is encoded to for the supervisor, or decoded from them without isolation; with finish()'s five
/// per-step metric series and the step costs): 3 x steps x (columns + 6) x 8 bytes. Saturates at SIZE_MAX.
std::size_t run_memory_bytes(std::size_t steps, std::size_t columns);
/// run_memory_bytes of a scenario's runs (duration_s, plant.timestep_s, trace_columns(s)) + chain_memory_bytes(s).
std::size_t run_memory_bytes(const Scenario& scenario);

/// Why a run ended early; none for a run that reached duration_s.
/// The controller_crashed/_timeout/_out_of_memory reasons come from the worker supervisor (engine/process_pool):
/// the worker running the controller died from a signal, ran over a control.*_deadline_s, or over its memory.
enum class FailureReason { none, theta_limit, rail_end, controller_failed, controller_nan, controller_exception,
                           plant_diverged, controller_crashed, controller_timeout, controller_out_of_memory };
/// Stable lowercase name used in metrics.json ("" for none).
const char* failure_reason_name(FailureReason reason);
/// True for the reasons that are the controller's fault (it failed, returned NaN, threw, crashed, hung or ran out of
/// memory), as opposed to the loop's outcome (theta limit, rail end, plant diverged).
bool is_controller_fault(FailureReason reason);

/// What one run produced: the physics-rate trace and its metrics.
struct RunResult {
  std::vector<std::string> columns;  ///< t, x, x_dot, theta, theta_dot, u, F, y_<output>..., x_ref[, u_cmd]
  std::vector<double> data;          ///< row-major, rows() x columns.size()
  std::size_t rows = 0;
  Metrics metrics;
  FailureReason failure = FailureReason::none;
  double failure_time_s = 0.0;
  std::string failure_detail;         ///< one line on why, with values (empty for none)
  RunStatistics controller_statistics; ///< the controller's run_statistics() at the end of the run
};

/// One closed loop of a scenario with one controller. The plant model, scenario and controller must outlive it.
class ClosedLoop {
 public:
  ClosedLoop(const plant::CartPoleModel& model, const Scenario& scenario, Controller& controller);
  /// Back to t = 0: plant state, controller, noise and disturbance streams (same seed, same noise).
  void reset();
  /// Advances one physics step (and runs the controller when a control tick is due). Returns false when the
  /// run is over (finished or failed). Allocates nothing.
  bool step();
  /// reset(), then step() until done; computes the metrics.
  RunResult run();
  bool failed() const { return failure_ != FailureReason::none; }
  std::size_t steps_done() const { return step_; }
  std::size_t total_steps() const { return total_steps_; }
  /// run_memory_bytes of this loop, granted to the harness (grant_run_memory) before its buffers were allocated.
  std::size_t memory_bytes() const { return memory_bytes_; }
  /// Finishes the result of the steps taken so far (metrics, trimmed trace); moves the trace out.
  RunResult finish();

 private:
  void fail(FailureReason reason, const char* format, ...) __attribute__((format(printf, 3, 4)));
  const plant::CartPoleModel& model_;
  const Scenario& scenario_;
  Controller& controller_;
  plant::CartPoleData data_;
  std::size_t total_steps_ = 0, steps_per_control_ = 1, step_ = 0, columns_ = 0;
  std::size_t memory_bytes_ = 0;       // run_memory_bytes(total_steps_, columns_)
  bool memory_granted_ = false;        // a worker's limit covers memory_bytes_ beside the controller's budget
  AddressSpaceReservation reserve_;    // the grant's part the buffers do not use yet, held while the controller runs
  double dt_s_ = 0.0;
  double u_hold_N_ = 0.0;              // the newest computed u that has arrived (after saturation and delays)
  double u_applied_N_ = 0.0;           // what the plant gets: u_hold_N_, or the actuator lag's state when lagged
  double u_max_N_ = 0.0;               // effective saturation: control.u_max and the actuator's, the smaller
  std::vector<double> y_;              // measured outputs of the last tick
  std::vector<double> x_ref_preview_;  // r(t + k T), k = 0 .. preview_samples - 1 (empty without preview)
  std::vector<int> output_state_index_;
  std::vector<double> trace_;          // total_steps x columns
  std::vector<double> step_cost_ns_;   // one per control tick
  std::size_t ticks_ = 0;
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  FailureReason failure_ = FailureReason::none;
  double failure_time_s_ = 0.0;
  std::array<char, 512> failure_detail_{};  // why the run failed, one line
  // Between controller and plant (docs/plants.md), sized at construction.
  struct PendingInput {
    double u_N;                // computed (saturated) u
    std::size_t arrival_step;  // the physics step from which the plant gets it
  };
  std::vector<PendingInput> pending_;  // ring of computed inputs not yet applied, oldest (first computed) first
  std::size_t pending_head_ = 0, pending_count_ = 0;
  bool input_delayed_ = false;         // scenario_.input_chain.delayed()
  bool u_cmd_column_ = false;          // has_u_cmd_column(scenario_)
  bool lagged_ = false;                // scenario_.input_chain.lagged()
  double lag_gain_ = 0.0;              // 1 - exp(-dt / tau): the exact per-step update of the first-order lag
  std::size_t delay_min_steps_ = 0, delay_max_steps_ = 0;  // input delay [steps], computation delay included
  double u_cmd_N_ = 0.0;               // the last computed u, saturated (trace column u_cmd)
  std::vector<std::size_t> measurement_delay_steps_;  // per output
  std::vector<std::array<double, 4>> history_;  // true state of step k at k % size (empty without measurement delay)
  std::mt19937_64 jitter_rng_;         // its own stream: seed ^ kJitterSeedMix (the noise stream is untouched)
  bool done_ = false;
  bool pass_true_state_ = false;  // the controller reads the true state (asked at reset())
  RunWatch* watch_ = nullptr;        // published progress for a supervising process (null: none)
};

}  // namespace ipbench::sim
