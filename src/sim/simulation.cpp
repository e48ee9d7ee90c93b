#include "sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <new>

#include "sim/run_watch.hpp"

namespace ipbench::sim {

const char* failure_reason_name(FailureReason r) {
  switch (r) {
    case FailureReason::none: return "";
    case FailureReason::theta_limit: return "theta_limit";
    case FailureReason::rail_end: return "rail_end";
    case FailureReason::controller_failed: return "controller_failed";
    case FailureReason::controller_nan: return "controller_nan";
    case FailureReason::controller_exception: return "controller_exception";
    case FailureReason::plant_diverged: return "plant_diverged";
    case FailureReason::controller_crashed: return "controller_crashed";
    case FailureReason::controller_timeout: return "controller_timeout";
    case FailureReason::controller_out_of_memory: return "controller_out_of_memory";
  }
  return "unknown";
}

bool is_controller_fault(FailureReason r) {
  switch (r) {
    case FailureReason::controller_failed:
    case FailureReason::controller_nan:
    case FailureReason::controller_exception:
    case FailureReason::controller_crashed:
    case FailureReason::controller_timeout:
    case FailureReason::controller_out_of_memory: return true;
    default: return false;
  }
}

std::size_t run_steps(double duration_s, double timestep_s) {
  const double steps = duration_s / timestep_s;
  if (!(steps < 9.0e18)) return std::numeric_limits<std::size_t>::max();  // inf, nan or past llround's range
  if (!(steps > 0.0)) return 0;
  return static_cast<std::size_t>(std::llround(steps));
}

std::size_t run_memory_bytes(std::size_t steps, std::size_t columns) {
  const double bytes = 3.0 * static_cast<double>(steps) * static_cast<double>(columns + 6) * sizeof(double);
  if (!(bytes < 1.8e19)) return std::numeric_limits<std::size_t>::max();
  return static_cast<std::size_t>(bytes);
}

namespace {

// Physics steps of a whole-step delay (the scenario checked it is one within 1e-9).
std::size_t delay_steps(double delay_s, double timestep_s) {
  return delay_s > 0.0 ? static_cast<std::size_t>(std::llround(delay_s / timestep_s)) : 0;
}

std::size_t steps_per_control(const Scenario& s, double timestep_s) {
  const auto n = static_cast<std::size_t>(std::llround(s.control_period_s / timestep_s));
  return n < 1 ? 1 : n;
}

// Rows of the true-state history the measurement delays need: the longest delay + 1, at most the run's steps + 1
// (a delay longer than the run reads only the initial state); 0 without measurement delay.
std::size_t history_rows(const Scenario& s, double timestep_s, std::size_t total_steps) {
  std::size_t longest = 0;
  for (const double d : s.sensors.delay_s) longest = std::max(longest, delay_steps(d, timestep_s));
  return longest == 0 ? 0 : std::min(longest, total_steps) + 1;
}

// Slots of the queue of computed inputs: the ticks of the longest delay, + 2; 0 when u is not delayed.
std::size_t pending_slots(const Scenario& s, double timestep_s, std::size_t total_steps) {
  if (!s.input_chain.delayed()) return 0;
  const std::size_t spc = steps_per_control(s, timestep_s);
  const std::size_t longest = delay_steps(s.input_chain.input_delay_max_s, timestep_s) + (s.input_chain.computation_delay ? spc : 0);
  return std::min(longest / spc, total_steps / spc + 1) + 2;
}

// Mixed into the run's seed for the stream of the input-delay jitter, so the noise stream stays as it was.
constexpr std::uint64_t kJitterSeedMix = 0x6a09e667f3bcc909ULL;

}  // namespace

std::size_t chain_memory_bytes(const Scenario& s) {
  const double dt = s.plant.timestep_s.value_or(0.0);
  if (!(dt > 0.0)) return 0;
  const std::size_t steps = run_steps(s.duration_s, dt);
  if (steps == std::numeric_limits<std::size_t>::max()) return 0;  // refused by the trace's own check
  return history_rows(s, dt, steps) * 4 * sizeof(double) + pending_slots(s, dt, steps) * 2 * sizeof(double);
}

std::size_t run_memory_bytes(const Scenario& s) {
  const std::size_t trace = run_memory_bytes(run_steps(s.duration_s, s.plant.timestep_s.value_or(0.0)), trace_columns(s));
  const std::size_t chain = chain_memory_bytes(s);
  return trace > std::numeric_limits<std::size_t>::max() - chain ? std::numeric_limits<std::size_t>::max() : trace + chain;
}

ClosedLoop::ClosedLoop(const plant::CartPoleModel& model, const Scenario& scenario, Controller& controller)
    : model_(model), scenario_(scenario), controller_(controller), data_(model) {
  dt_s_ = model.timestep_s();
  u_max_N_ = effective_u_max_N(scenario, model);
  total_steps_ = run_steps(scenario.duration_s, dt_s_);
  steps_per_control_ = steps_per_control(scenario, dt_s_);
  for (const auto& name : scenario.sensors.outputs) output_state_index_.push_back(control::state_index(name));
  y_.assign(output_state_index_.size(), 0.0);
  x_ref_preview_.assign(static_cast<std::size_t>(preview_samples(scenario)), 0.0);
  columns_ = trace_columns(scenario);  // ..., y_<output>..., x_ref[, u_cmd]
  input_delayed_ = scenario.input_chain.delayed();
  u_cmd_column_ = has_u_cmd_column(scenario);
  lagged_ = scenario.input_chain.lagged();
  // a' = (u - a) / tau with u held over a step of dt has the exact solution a(t + dt) = a + (1 - e^{-dt/tau}) (u - a);
  // -expm1 keeps the gain accurate when tau is much longer than dt.
  lag_gain_ = lagged_ ? -std::expm1(-dt_s_ / scenario.input_chain.actuator_lag_s) : 0.0;
  const std::size_t computation_steps = scenario.input_chain.computation_delay ? steps_per_control_ : 0;
  delay_min_steps_ = delay_steps(scenario.input_chain.input_delay_s, dt_s_) + computation_steps;
  delay_max_steps_ = delay_steps(scenario.input_chain.input_delay_max_s, dt_s_) + computation_steps;
  for (std::size_t i = 0; i < y_.size(); ++i)
    measurement_delay_steps_.push_back(i < scenario.sensors.delay_s.size() ? delay_steps(scenario.sensors.delay_s[i], dt_s_) : 0);
  // In an isolated worker, the limit grows by what the harness is about to take before it takes it: the trace is the
  // harness's memory, not the controller's (control.worker_memory_MiB).
  memory_bytes_ = run_memory_bytes(total_steps_, columns_) + chain_memory_bytes(scenario);
  memory_granted_ = grant_run_memory(memory_bytes_);
  trace_.assign(total_steps_ * columns_, 0.0);
  step_cost_ns_.assign(total_steps_ / steps_per_control_ + 1, 0.0);
  history_.assign(history_rows(scenario, dt_s_, total_steps_), std::array<double, 4>{});
  pending_.assign(pending_slots(scenario, dt_s_, total_steps_), PendingInput{0.0, 0});
}

void ClosedLoop::reset() {
  if (memory_granted_) {
    // While the controller runs, the part of the grant the buffers do not use yet is held back as address space, so
    // the controller's own allocations still meet the limit at control.worker_memory_MiB. finish() lets it go just
    // before it allocates the result.
    const std::size_t held = (trace_.capacity() + step_cost_ns_.capacity()) * sizeof(double) +
                             history_.capacity() * sizeof(history_[0]) + pending_.capacity() * sizeof(PendingInput);
    reserve_.hold(memory_bytes_ > held ? memory_bytes_ - held : 0);
  }
  // The run's deadline covers the controller's reset() too.
  watch_ = active_watch();
  if (watch_) {
    watch_->run_deadline_s.store(scenario_.limits.run_deadline_s, std::memory_order_relaxed);
    watch_->phase_deadline_s.store(scenario_.limits.step_deadline_s, std::memory_order_relaxed);
    watch_->t_s.store(0.0, std::memory_order_relaxed);
    watch_->run_start_ns.store(monotonic_ns(), std::memory_order_relaxed);
    watch_->phase.store(RunWatch::running, std::memory_order_release);
  }
  data_.reset(scenario_.initial_state);
  controller_.reset();
  // Only a controller whose configuration reads the true state gets it (its type declared the capability, which
  // engine::configure_controller checks); every other one sees a null StepInput::true_state.
  pass_true_state_ = controller_.reads_true_state();
  noise_rng_.seed(scenario_.seed);
  normal_.reset();
  jitter_rng_.seed(scenario_.seed ^ kJitterSeedMix);
  pending_head_ = 0;
  pending_count_ = 0;
  u_cmd_N_ = 0.0;
  u_hold_N_ = 0.0;
  u_applied_N_ = 0.0;  // the lag starts from rest
  step_ = 0;
  ticks_ = 0;
  failure_ = FailureReason::none;
  failure_time_s_ = 0.0;
  failure_detail_[0] = '\0';
  done_ = false;
}

void ClosedLoop::fail(FailureReason reason, const char* format, ...) {
  // Formatted into a fixed buffer: the hot loop allocates nothing, even on the step that fails.
  va_list args;
  va_start(args, format);
  std::vsnprintf(failure_detail_.data(), failure_detail_.size(), format, args);
  va_end(args);
  failure_ = reason;
  failure_time_s_ = static_cast<double>(step_) * dt_s_;
  done_ = true;
}

bool ClosedLoop::step() {
  if (done_) return false;
  // Time from the step index, not by accumulation, so event times are exact across runs.
  const double t = static_cast<double>(step_) * dt_s_;
  const std::array<double, 4> s = data_.state();
  if (!history_.empty()) history_[step_ % history_.size()] = s;
  if (step_ % steps_per_control_ == 0) {
    // Measurement: the true state `delay` steps ago (the state at t = 0 before that), + noise, quantized to the
    // nearest whole count (halves away from zero). With the defaults this is s + noise, exactly as before.
    for (std::size_t i = 0; i < y_.size(); ++i) {
      const std::size_t d = measurement_delay_steps_[i];
      const double truth = d == 0 ? s[output_state_index_[i]]
                                  : history_[(step_ >= d ? step_ - d : 0) % history_.size()][output_state_index_[i]];
      y_[i] = truth + scenario_.sensors.noise_std[i] * normal_(noise_rng_);
      const double q = scenario_.sensors.resolution.empty() ? 0.0 : scenario_.sensors.resolution[i];
      if (q > 0.0) y_[i] = q * std::round(y_[i] / q);
    }
    StepInput in;
    in.t_s = t;
    in.y = y_.data();
    in.num_outputs = static_cast<int>(y_.size());
    in.x_ref_m = scenario_.reference.at(t);
    in.true_state = pass_true_state_ ? s.data() : nullptr;
    if (!x_ref_preview_.empty()) {
      for (std::size_t k = 0; k < x_ref_preview_.size(); ++k)
        x_ref_preview_[k] = scenario_.reference.at(t + static_cast<double>(k) * scenario_.control_period_s);
      in.x_ref_preview_m = x_ref_preview_.data();
    }
    double u = 0.0;
    StepStatus status = StepStatus::failed;
    const auto t0 = std::chrono::steady_clock::now();
    if (watch_) {
      // steady_clock is CLOCK_MONOTONIC on Linux: the supervisor compares this stamp with its own clock.
      watch_->t_s.store(t, std::memory_order_relaxed);
      watch_->phase_start_ns.store(std::chrono::duration_cast<std::chrono::nanoseconds>(t0.time_since_epoch()).count(),
                                   std::memory_order_relaxed);
      watch_->phase.store(RunWatch::computing, std::memory_order_release);
    }
    try {
      status = controller_.compute(in, u);
    } catch (const std::bad_alloc&) {
      fail(FailureReason::controller_out_of_memory, "compute() ran out of memory (std::bad_alloc)");
      return false;
    } catch (const std::exception& e) {
      fail(FailureReason::controller_exception, "compute() threw: %s", e.what());
      return false;
    } catch (...) {
      fail(FailureReason::controller_exception, "compute() threw an exception that is not a std::exception");
      return false;
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (watch_) watch_->phase.store(RunWatch::running, std::memory_order_release);
    if (ticks_ < step_cost_ns_.size())
      step_cost_ns_[ticks_++] = static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
    if (status != StepStatus::ok) {
      fail(FailureReason::controller_failed, "compute() returned StepStatus::failed");
      return false;
    }
    if (!std::isfinite(u)) {
      fail(FailureReason::controller_nan, "compute() returned u = %g", u);  // u's unit is the plant's (N or V)
      return false;
    }
    u_cmd_N_ = saturate_force_N(u, u_max_N_);
    if (!input_delayed_) {
      u_hold_N_ = u_cmd_N_;
    } else {
      // Into the queue with its arrival step: the input delay, a uniform whole-step draw from the jitter stream
      // when input_delay_max_s > input_delay_s, and one period more with computation_delay.
      std::size_t d = delay_min_steps_;
      if (delay_max_steps_ > delay_min_steps_) d += static_cast<std::size_t>(jitter_rng_() % (delay_max_steps_ - delay_min_steps_ + 1));
      if (pending_count_ == pending_.size()) {  // cannot happen (sized for the longest delay); keep the newest
        pending_head_ = (pending_head_ + 1) % pending_.size();
        --pending_count_;
      }
      pending_[(pending_head_ + pending_count_) % pending_.size()] = PendingInput{u_cmd_N_, step_ + d};
      ++pending_count_;
    }
  }
  if (input_delayed_) {
    // The plant gets the most recently computed input that has arrived; older ones still in the queue were
    // overtaken and are dropped with it (never applied after a newer one). Until the first arrives, u = 0.
    std::size_t newest = pending_count_;
    for (std::size_t k = 0; k < pending_count_; ++k)
      if (pending_[(pending_head_ + k) % pending_.size()].arrival_step <= step_) newest = k;
    if (newest < pending_count_) {
      u_hold_N_ = pending_[(pending_head_ + newest) % pending_.size()].u_N;
      pending_head_ = (pending_head_ + newest + 1) % pending_.size();
      pending_count_ -= newest + 1;
    }
  }
  // The actuator lag: over this step the plant gets the lag's state at t (0 at t = 0: u starts from rest), as MuJoCo's
  // filter actuator applies its activation of the start of the step; below, after it is applied, the state moves
  // exactly to its value at t + dt under the held input. Without a lag the plant gets the held input itself.
  if (!lagged_) u_applied_N_ = u_hold_N_;
  // Disturbance force at the step's midpoint: robust to rounding at pulse edges, exact for a held pulse.
  const double F = scenario_.disturbances.force_N(t + 0.5 * dt_s_);
  const double J = scenario_.disturbances.impulse_Ns(t, t + dt_s_);
  if (J != 0.0) data_.apply_cart_impulse(J);
  const std::array<double, 4> s_logged = J != 0.0 ? data_.state() : s;
  double* row = &trace_[step_ * columns_];
  row[0] = t;
  for (int i = 0; i < 4; ++i) row[1 + i] = s_logged[i];
  row[5] = u_applied_N_;  // what the plant got; the metrics' u (max_abs_u, control_energy) is this column
  row[6] = F + J / dt_s_;  // an ideal impulse is shown as its mean force over the step
  for (std::size_t i = 0; i < y_.size(); ++i) row[7 + i] = y_[i];
  row[7 + y_.size()] = scenario_.reference.at(t);
  if (u_cmd_column_) row[8 + y_.size()] = u_cmd_N_;  // u_cmd: computed and saturated, before the delay and the lag
  data_.set_forces(u_applied_N_, F);  // u through plant.actuator when set, F always as a force on the cart
  if (lagged_) u_applied_N_ += lag_gain_ * (u_hold_N_ - u_applied_N_);  // the lag's state at t + dt
  const bool ok = data_.step();
  ++step_;
  if (!ok) {
    fail(FailureReason::plant_diverged, "MuJoCo's state became non-finite or unstable under u = %g and F = %g N",
         row[5], F);
    return false;
  }
  const std::array<double, 4> after = data_.state();
  if (std::abs(after[2]) > scenario_.failure.max_abs_theta_rad) {
    fail(FailureReason::theta_limit, "abs(theta) = %.4g rad beyond failure.max_abs_theta_rad = %g rad",
         std::abs(after[2]), scenario_.failure.max_abs_theta_rad);
    return false;
  }
  if (after[0] >= model_.rail_max_m() - scenario_.failure.rail_margin_m - 1e-9 ||
      after[0] <= model_.rail_min_m() + scenario_.failure.rail_margin_m + 1e-9) {
    fail(FailureReason::rail_end, "x = %.4g m reached the rail end (rail [%g, %g] m, failure.rail_margin_m = %g m)",
         after[0], model_.rail_min_m(), model_.rail_max_m(), scenario_.failure.rail_margin_m);
    return false;
  }
  if (step_ >= total_steps_) {
    done_ = true;
    return false;
  }
  return true;
}

RunResult ClosedLoop::finish() {
  reserve_.release();
  RunResult r;
  r.columns = {"t", "x", "x_dot", "theta", "theta_dot", "u", "F"};
  for (const auto& o : scenario_.sensors.outputs) r.columns.push_back("y_" + o);
  r.columns.push_back("x_ref");
  if (u_cmd_column_) r.columns.push_back("u_cmd");
  r.rows = step_;
  r.data.assign(trace_.begin(), trace_.begin() + static_cast<std::ptrdiff_t>(step_ * columns_));
  std::vector<double> t(step_), x(step_), th(step_), u(step_), ref(step_);
  for (std::size_t k = 0; k < step_; ++k) {
    t[k] = r.data[k * columns_ + 0];
    x[k] = r.data[k * columns_ + 1];
    th[k] = r.data[k * columns_ + 3];
    u[k] = r.data[k * columns_ + 5];
    ref[k] = r.data[k * columns_ + 7 + y_.size()];
  }
  r.metrics = compute_metrics({t.data(), x.data(), th.data(), u.data(), step_, dt_s_, ref.data()},
                              scenario_.disturbances.onset_s(), 0.0, scenario_.metrics);
  std::vector<double> costs(step_cost_ns_.begin(), step_cost_ns_.begin() + static_cast<std::ptrdiff_t>(ticks_));
  r.metrics.step_cost_ns = median_in_place(costs);
  r.failure = failure_;
  r.failure_time_s = failure_time_s_;
  if (failure_ != FailureReason::none) r.failure_detail = failure_detail_.data();
  r.controller_statistics = controller_.run_statistics();
  if (watch_) {
    watch_->phase_start_ns.store(monotonic_ns(), std::memory_order_relaxed);
    watch_->phase.store(RunWatch::idle, std::memory_order_release);
  }
  return r;
}

RunResult ClosedLoop::run() {
  reset();
  while (step()) {
  }
  return finish();
}

}  // namespace ipbench::sim
