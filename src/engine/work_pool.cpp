#include "engine/work_pool.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace ipbench::engine {

int resolve_jobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned n = std::thread::hardware_concurrency();
  return n ? static_cast<int>(n) : 2;
}

void run_work(std::size_t count, const std::function<void(std::size_t)>& work, const WorkOptions& opts) {
  const int workers = static_cast<int>(std::clamp<std::size_t>(static_cast<std::size_t>(resolve_jobs(opts.jobs)), 1,
                                                               std::max<std::size_t>(count, 1)));
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::condition_variable changed;
  std::size_t done = 0;  // guarded by mu, as are the two below
  std::size_t failed_index = count;
  std::exception_ptr failure;
  auto stop_requested = [&] { return opts.cancel && opts.cancel->load(); };
  auto worker = [&] {
    for (;;) {
      {
        std::lock_guard<std::mutex> l(mu);
        if (failure) return;
      }
      if (stop_requested()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      std::exception_ptr e;
      try {
        work(i);
      } catch (...) {
        e = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> l(mu);
        ++done;
        if (e && i < failed_index) {
          failed_index = i;
          failure = e;
        }
      }
      changed.notify_all();
    }
  };

  const bool tty = opts.progress && ::isatty(STDERR_FILENO);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers));
  for (int j = 0; j < workers; ++j) pool.emplace_back(worker);
  const auto start = std::chrono::steady_clock::now();
  std::size_t last_reported = 0;
  {
    std::unique_lock<std::mutex> l(mu);
    for (;;) {
      const bool finished = changed.wait_for(l, std::chrono::milliseconds(tty ? 100 : 250),
                                             [&] { return done == count || failure || stop_requested(); });
      const std::size_t d = done;
      if (opts.progress && !failure) {
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const std::size_t total = std::max<std::size_t>(count, 1);
        if (tty) {
          const int width = 40, filled = static_cast<int>(width * d / total);
          *opts.progress << fmt::format("\r[{}{}] {}/{} {}, {:.0f} s", std::string(filled, '#'),
                                        std::string(width - filled, ' '), d, count, opts.unit, secs)
                         << std::flush;
        } else if (d * 10 / total > last_reported * 10 / total) {
          *opts.progress << fmt::format("progress: {}/{} {}, {:.0f} s\n", d, count, opts.unit, secs) << std::flush;
          last_reported = d;
        }
      }
      if (finished) break;
    }
  }
  for (auto& t : pool) t.join();
  if (tty) *opts.progress << "\n";
  if (failure) std::rethrow_exception(failure);
  if (next.load() < count || done < count) throw WorkCancelled(fmt::format("cancelled after {} of {} {}", done, count, opts.unit));
}

}  // namespace ipbench::engine
