#pragma once
// Runs a list of independent work items on a pool of threads. Results come back in item order whatever the
// number of workers, so outputs depend only on the items; the first failure (by item index) is rethrown after
// the workers stop; a cancel flag stops the pool between items.
#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ipbench::engine {

/// Thrown by run_work when the cancel flag was raised before every item was done.
struct WorkCancelled : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct WorkOptions {
  int jobs = 0;                                  ///< worker threads; 0 = one per core
  std::string unit = "items";                    ///< what the progress line counts
  std::ostream* progress = nullptr;              ///< a bar on a terminal, a line every 10 % otherwise; null = quiet
  const std::atomic<bool>* cancel = nullptr;     ///< raised (by a signal handler, say): stop taking new items
};

/// Worker count for a requested --jobs value (0 = one per core, at least 1).
int resolve_jobs(int jobs);

/// The progress display of a pool: on a terminal one bar line that fits its width, with the elapsed time and an
/// estimate of the time left; elsewhere one line per tenth done.
class ProgressMeter {
 public:
  ProgressMeter(const WorkOptions& opts, std::size_t count);
  /// Reports `done` items finished (redrawn at most every 0.1 s on a terminal).
  void update(std::size_t done);
  /// Ends the bar's line.
  void finish();

 private:
  std::ostream* out_;
  std::string unit_;
  std::size_t count_, last_reported_ = 0;
  bool tty_, drawn_ = false;
  double start_s_, last_draw_s_ = -1.0;
};

/// Calls work(i) for i in [0, count) on opts.jobs threads; item i's exception, if any, is kept, the other workers
/// finish their current item and take no new ones, and the exception of the lowest failing index is rethrown.
void run_work(std::size_t count, const std::function<void(std::size_t)>& work, const WorkOptions& opts = {});

/// run_work collecting work(i)'s results in item order.
template <class T>
std::vector<T> map_work(std::size_t count, const std::function<T(std::size_t)>& work, const WorkOptions& opts = {}) {
  std::vector<std::optional<T>> slots(count);
  run_work(count, [&](std::size_t i) { slots[i].emplace(work(i)); }, opts);
  std::vector<T> out;
  out.reserve(count);
  for (auto& s : slots) out.push_back(std::move(*s));
  return out;
}

}  // namespace ipbench::engine
