#pragma once
// Runs work items in forked worker processes, so a controller that crashes, hangs or eats memory costs only the
// items it was running. The parent stays single-threaded and supervises: it hands items to workers over pipes,
// reads their encoded results back, stops a worker whose compute(), run or configure() is over its deadline
// (published through sim::RunWatch in shared memory), classifies a worker's death (signal, deadline, memory)
// and forks a fresh worker for the remaining items. Results come back in item order, as with run_work.
#include <cstddef>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "engine/work_pool.hpp"
#include "sim/simulation.hpp"

namespace ipbench::engine {

/// Where controller code runs: in forked worker processes (a crash costs only its own items) or in threads of
/// this process (no protection; for debugging under gdb and for measuring the isolation's cost).
enum class Isolation { process, none };
/// "process" or "none".
const char* isolation_name(Isolation isolation);

/// Code that must run around each fork() of a worker: an embedded interpreter's fork protocol (the Python
/// bindings take the GIL before it and re-initialise the interpreter in the child, as os.fork() does). None by
/// default; the hooks of the last call stay in force for the process.
struct ForkHooks {
  void (*before)() = nullptr;
  void (*after_in_parent)() = nullptr;
  void (*after_in_child)() = nullptr;
};
void set_fork_hooks(ForkHooks hooks);

/// Why an isolated item has no result: its worker died or was stopped while running it.
struct WorkerFailure {
  sim::FailureReason reason = sim::FailureReason::controller_crashed;  ///< _crashed, _timeout or _out_of_memory
  std::string detail;  ///< one line: the signal or limit, and where (configure(), compute() at t = ...)
  double t_s = std::numeric_limits<double>::quiet_NaN();  ///< simulated time it happened at (NaN: not in a run)
};

struct IsolationOptions {
  Isolation mode = Isolation::process;
  double worker_memory_MiB = 4096.0;  ///< address space a worker may add to what it inherits (not under ASan)
  /// Longest stretch an item may spend outside configure(), compute() and runs (a controller's reset() or
  /// destructor, say) [s]; the scenario's control.configure_deadline_s.
  double idle_deadline_s = 120.0;
  /// Where the workers' stdout and stderr go, prefixed with the item's label and capped (null: std::cerr).
  std::ostream* worker_output = nullptr;
  /// Names item i in forwarded output (e.g. "ctms/pid/pulse/0"); null: "item i".
  std::function<std::string(std::size_t)> label;
};

/// What one isolated item produced: work(i)'s bytes, or why its worker failed.
struct IsolatedResult {
  std::string bytes;
  std::optional<WorkerFailure> failure;
};

/// Calls work(i) for i in [0, count) in min(opts.jobs, count) forked workers (iso.mode is ignored: always
/// processes). An exception thrown by work(i) is carried back; as in run_work, no new items start and the
/// exception of the lowest failing index is rethrown (ConfigError, PlantError and DesignError keep their type,
/// others become std::runtime_error). on_done(i, result), when given, sees each result as it arrives (in this
/// process, in completion order). The calling process must be single-threaded (fork).
std::vector<IsolatedResult> map_isolated(std::size_t count, const std::function<std::string(std::size_t)>& work,
                                         const WorkOptions& opts, const IsolationOptions& iso,
                                         const std::function<void(std::size_t, const IsolatedResult&)>& on_done = {});

/// How items of type T cross the process boundary, and what stands for an item whose worker failed.
template <class T>
struct Codec {
  std::function<std::string(const T&)> encode;
  std::function<T(const std::string&)> decode;
  std::function<T(std::size_t, const WorkerFailure&)> failed;
};

/// map_work with the isolation of iso.mode: in worker processes or in threads. Results pass through the codec in
/// both modes, so what a command writes cannot depend on the mode. on_result(i, result), when given, is called in
/// this process as each item finishes (serialized, in completion order).
template <class T>
std::vector<T> map_contained(std::size_t count, const std::function<T(std::size_t)>& work, const Codec<T>& codec,
                             const WorkOptions& opts, const IsolationOptions& iso,
                             const std::function<void(std::size_t, const T&)>& on_result = {}) {
  if (iso.mode == Isolation::none) {
    std::mutex mu;
    return map_work<T>(
        count,
        [&](std::size_t i) {
          T r = codec.decode(codec.encode(work(i)));
          if (on_result) {
            std::lock_guard<std::mutex> l(mu);
            on_result(i, r);
          }
          return r;
        },
        opts);
  }
  std::vector<std::optional<T>> slots(count);
  map_isolated(count, [&](std::size_t i) { return codec.encode(work(i)); }, opts, iso,
               [&](std::size_t i, const IsolatedResult& r) {
                 slots[i].emplace(r.failure ? codec.failed(i, *r.failure) : codec.decode(r.bytes));
                 if (on_result) on_result(i, *slots[i]);
               });
  std::vector<T> out;
  out.reserve(count);
  for (auto& s : slots) out.push_back(std::move(*s));
  return out;
}

/// A RunResult as bytes and back (for results that cross the process boundary).
std::string encode_run(const sim::RunResult& result);
sim::RunResult decode_run(const std::string& bytes);
/// The result of a run that never finished because its worker failed: no trace, the failure and its detail.
sim::RunResult failed_run(const WorkerFailure& failure);
/// The codec of closed-loop runs.
Codec<sim::RunResult> run_codec();

/// The linear part of a design report (state_space, time_base, reads_true_state) as bytes and back: what loop analysis needs.
std::string encode_linear_design(const DesignReport& report);
DesignReport decode_linear_design(const std::string& bytes);

}  // namespace ipbench::engine
