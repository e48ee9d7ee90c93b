#pragma once
// What a worker process is doing right now, published for the process that supervises it. The watch lives in
// memory shared with the supervisor (engine/process_pool), which stops a worker whose compute(), run or
// configure() is over its deadline. Only lock-free atomics: the worker writes it in the hot loop and from
// signal handlers, the supervisor reads it from another process.
#include <atomic>
#include <cstddef>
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

/// The harness's memory for one closed-loop run (its trace and metrics, sim::run_memory_bytes) is not the
/// controller's: an isolated worker limits its address space to what it started with + control.worker_memory_MiB
/// for the controller + a grant for the harness. A worker installs a hook (engine/process_pool does, in each worker it
/// forks) that raises its limit to cover `bytes` of harness memory and returns whether a limit is in force; the
/// closed loop calls grant_run_memory() before it allocates its buffers.
using RunMemoryGrantHook = bool (*)(std::size_t bytes);
void set_run_memory_grant_hook(RunMemoryGrantHook hook);
/// Asks the worker's limit to cover `bytes` of harness memory for the run about to start. False, and nothing done,
/// outside isolated workers (no hook) and where no limit is in force (under ASan, say).
bool grant_run_memory(std::size_t bytes);

/// Address space held back, never touched (an anonymous PROT_NONE mapping: it counts towards RLIMIT_AS but costs
/// no memory). The closed loop holds the part of its grant its buffers do not use yet (what finish() and the
/// result's encoding will take) while the controller runs, so that the controller's allocations meet the limit at
/// control.worker_memory_MiB, not at worker_memory_MiB plus the harness's unused grant.
class AddressSpaceReservation {
 public:
  AddressSpaceReservation() = default;
  ~AddressSpaceReservation() { release(); }
  AddressSpaceReservation(const AddressSpaceReservation&) = delete;
  AddressSpaceReservation& operator=(const AddressSpaceReservation&) = delete;
  AddressSpaceReservation(AddressSpaceReservation&& other) noexcept;
  AddressSpaceReservation& operator=(AddressSpaceReservation&& other) noexcept;
  /// Holds `bytes` (rounded up to pages) instead of what was held; false when the mapping failed (nothing held).
  bool hold(std::size_t bytes);
  void release() noexcept;
  std::size_t bytes() const { return bytes_; }

 private:
  void* base_ = nullptr;
  std::size_t bytes_ = 0;
};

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
