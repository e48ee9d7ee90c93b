#pragma once
// What a worker process is doing right now, published for the process that supervises it. The watch lives in
// memory shared with the supervisor (engine/process_pool), which stops a worker whose compute(), run or
// configure() is over its deadline. Only lock-free atomics: the worker writes it in the hot loop and from
// signal handlers, the supervisor reads it from another process.
#include <atomic>
#include <cstdint>

namespace ipbench::sim {

/// The phase a worker is in, with the wall-clock deadline that applies to it.
struct RunWatch {
  enum Phase : int { idle = 0, configuring = 1, running = 2, computing = 3, reporting = 4 };
  std::atomic<int> phase{idle};
  std::atomic<std::int64_t> phase_start_ns{0};  ///< monotonic clock when the phase began [ns]
  std::atomic<std::int64_t> run_start_ns{0};    ///< monotonic clock when the current closed-loop run began [ns]
  std::atomic<double> t_s{0.0};                 ///< simulated time of the compute() call in progress [s]
  std::atomic<double> phase_deadline_s{0.0};    ///< limit of configure() or of one compute() [s] (inf: none)
  std::atomic<double> run_deadline_s{0.0};      ///< limit of the whole closed-loop run [s] (inf: none)
};
static_assert(std::atomic<double>::is_always_lock_free && std::atomic<std::int64_t>::is_always_lock_free);

/// The watch of this process: null (the default) outside isolated workers, where nothing is published.
RunWatch* active_watch();
/// Installs the watch of this process (engine/process_pool does, in each worker it forks).
void set_active_watch(RunWatch* watch);
/// The true state handed, in isolated workers, to a plugin that did not declare it reads the true state: a page that
/// may not be read (PROT_NONE, mapped once per process, inherited by forked workers), so such a read kills the
/// worker with SIGSEGV at an address the supervisor recognizes (is_true_state_guard) and the run fails with a
/// message naming the true state instead of a bare crash. Null when the page cannot be mapped.
const double* true_state_guard();
/// Whether addr lies in the guard page of true_state_guard() (async-signal-safe: reads one pointer).
bool is_true_state_guard(const void* addr) noexcept;

/// CLOCK_MONOTONIC [ns], the clock every deadline is measured on.
std::int64_t monotonic_ns();

/// Marks a call of controller code outside the closed loop (configure(), design_report()) limited to deadline_s,
/// for as long as the guard lives.
class WatchedCall {
 public:
  WatchedCall(RunWatch::Phase phase, double deadline_s);
  ~WatchedCall();
  WatchedCall(const WatchedCall&) = delete;
  WatchedCall& operator=(const WatchedCall&) = delete;

 private:
  RunWatch* watch_;
};

}  // namespace ipbench::sim
