#include "sim/run_watch.hpp"

#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>

namespace ipbench::sim {

namespace {
std::atomic<RunWatch*> g_watch{nullptr};
}

namespace {
std::atomic<const char*> g_guard{nullptr};
std::size_t guard_size() { return static_cast<std::size_t>(::sysconf(_SC_PAGESIZE)); }
}  // namespace

const double* true_state_guard() {
  static const char* page = [] {
    void* p = ::mmap(nullptr, guard_size(), PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    const char* c = p == MAP_FAILED ? nullptr : static_cast<const char*>(p);
    g_guard.store(c);
    return c;
  }();
  return reinterpret_cast<const double*>(page);
}

bool is_true_state_guard(const void* addr) noexcept {
  const char* page = g_guard.load();
  if (!page || !addr) return false;
  const auto a = reinterpret_cast<std::uintptr_t>(addr), p = reinterpret_cast<std::uintptr_t>(page);
  return a >= p && a - p < 4096;  // a read of true_state[i], i < 512
}

namespace {
std::atomic<RunMemoryGrantHook> g_grant_hook{nullptr};
}

void set_run_memory_grant_hook(RunMemoryGrantHook hook) { g_grant_hook.store(hook); }

bool grant_run_memory(std::size_t bytes) {
  const RunMemoryGrantHook hook = g_grant_hook.load();
  return hook != nullptr && hook(bytes);
}

AddressSpaceReservation::AddressSpaceReservation(AddressSpaceReservation&& other) noexcept
    : base_(other.base_), bytes_(other.bytes_) {
  other.base_ = nullptr;
  other.bytes_ = 0;
}

AddressSpaceReservation& AddressSpaceReservation::operator=(AddressSpaceReservation&& other) noexcept {
  if (this != &other) {
    release();
    base_ = other.base_;
    bytes_ = other.bytes_;
    other.base_ = nullptr;
    other.bytes_ = 0;
  }
  return *this;
}

bool AddressSpaceReservation::hold(std::size_t bytes) {
  release();
  if (bytes == 0) return true;
  const std::size_t page = guard_size();
  const std::size_t rounded = (bytes + page - 1) / page * page;
  void* p = ::mmap(nullptr, rounded, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) return false;
  base_ = p;
  bytes_ = rounded;
  return true;
}

void AddressSpaceReservation::release() noexcept {
  if (base_) ::munmap(base_, bytes_);
  base_ = nullptr;
  bytes_ = 0;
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
