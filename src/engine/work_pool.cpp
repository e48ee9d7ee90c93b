#include "engine/work_pool.hpp"

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace ipbench::engine {

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Columns of the terminal on stderr (COLUMNS, then 80, when it does not say).
int terminal_columns() {
  winsize ws{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  if (const char* c = std::getenv("COLUMNS")) {
    const int n = std::atoi(c);
    if (n > 0) return n;
  }
  return 80;
}

std::string duration_text(double s) {
  if (!(s >= 0) || !std::isfinite(s)) return "?";
  if (s < 100) return fmt::format("{:.0f} s", s);
  if (s < 6000) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

}  // namespace

ProgressMeter::ProgressMeter(const WorkOptions& opts, std::size_t count)
    : out_(opts.progress), unit_(opts.unit), count_(count), tty_(opts.progress && ::isatty(STDERR_FILENO)),
      start_s_(now_s()) {}

void ProgressMeter::update(std::size_t done) {
  if (!out_) return;
  const double now = now_s(), elapsed = now - start_s_;
  const std::size_t total = std::max<std::size_t>(count_, 1);
  if (!tty_) {
    if (done * 10 / total > last_reported_ * 10 / total) {
      *out_ << fmt::format("progress: {}/{} {}, {}\n", done, count_, unit_, duration_text(elapsed)) << std::flush;
      last_reported_ = done;
    }
    return;
  }
  if (done < count_ && now - last_draw_s_ < 0.1) return;
  last_draw_s_ = now;
  const std::string eta = done > 0 && done < count_
                              ? ", " + duration_text(elapsed / static_cast<double>(done) * static_cast<double>(count_ - done)) + " left"
                              : "";
  const std::string text = fmt::format(" {}/{} {}, {}{}", done, count_, unit_, duration_text(elapsed), eta);
  // One line that never wraps: the bar takes what the text leaves, and goes when the terminal is too narrow.
  const int columns = terminal_columns() - 1;
  const int bar = std::min<int>(40, columns - static_cast<int>(text.size()) - 2);
  std::string line;
  if (bar >= 10) {
    const int filled = static_cast<int>(static_cast<std::size_t>(bar) * done / total);
    line = "[" + std::string(filled, '#') + std::string(bar - filled, ' ') + "]" + text;
  } else {
    line = text.substr(1);
  }
  if (static_cast<int>(line.size()) > columns) line.resize(std::max(columns, 0));
  *out_ << "\r" << line << "\x1b[K" << std::flush;
  drawn_ = true;
}

void ProgressMeter::finish() {
  if (!out_ || !tty_ || !drawn_) return;
  *out_ << "\n" << std::flush;
  drawn_ = false;
}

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

  ProgressMeter meter(opts, count);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers));
  for (int j = 0; j < workers; ++j) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> l(mu);
    for (;;) {
      const bool finished = changed.wait_for(l, std::chrono::milliseconds(100),
                                             [&] { return done == count || failure || stop_requested(); });
      if (!failure) meter.update(done);
      if (finished) break;
    }
  }
  for (auto& t : pool) t.join();
  meter.finish();
  if (failure) std::rethrow_exception(failure);
  if (next.load() < count || done < count) throw WorkCancelled(fmt::format("cancelled after {} of {} {}", done, count, opts.unit));
}

}  // namespace ipbench::engine
