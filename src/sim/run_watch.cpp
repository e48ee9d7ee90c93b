#include "sim/run_watch.hpp"

#include <time.h>

namespace ipbench::sim {

namespace {
std::atomic<RunWatch*> g_watch{nullptr};
}

RunWatch* active_watch() { return g_watch.load(std::memory_order_relaxed); }
void set_active_watch(RunWatch* watch) { g_watch.store(watch, std::memory_order_relaxed); }

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

WatchedCall::WatchedCall(RunWatch::Phase phase, double deadline_s) : watch_(active_watch()) {
  if (!watch_) return;
  watch_->phase_deadline_s.store(deadline_s, std::memory_order_relaxed);
  watch_->phase_start_ns.store(monotonic_ns(), std::memory_order_relaxed);
  watch_->phase.store(phase, std::memory_order_release);
}

WatchedCall::~WatchedCall() {
  if (!watch_) return;
  watch_->phase_start_ns.store(monotonic_ns(), std::memory_order_relaxed);
  watch_->phase.store(RunWatch::idle, std::memory_order_release);
}

}  // namespace ipbench::sim
