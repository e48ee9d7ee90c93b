// compute() of pid, fuzzy (fuzzylite inference) and fsmc (fuzzylite scheduler) allocates nothing: global
// operator new is counted while the closed loop steps through a pulse, noise and saturation.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "controllers/registry.hpp"
#include "sim/app.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace ipbench;

class NoAllocation : public ::testing::TestWithParam<const char*> {};

TEST_P(NoAllocation, ClosedLoopStepsAllocateNothing) {
  for (const std::string preset : {"paper", "ctms"}) {
    sim::ScenarioOverrides o;
    o.preset = preset;
    o.controllers = {GetParam()};
    // Two pulses that drive u into the limit exercise the anti-windup, the switching term and the saturated rules.
    o.set = {std::string("control.u_max_N=") + (preset == "paper" ? "1.0" : "2.0"),
             "disturbances=[{type: pulse, start_s: 0.5, duration_s: 0.1, amplitude_N: 1.0}, "
             "{type: pulse, start_s: 2.0, duration_s: 0.1, amplitude_N: -1.5}]"};
    const sim::Scenario s = sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o);
    const plant::CartPoleModel model = sim::load_plant(s);
    auto cc = sim::configure_controller(s, s.controllers.front(), builtin_controllers(), sim::make_context(s, model));
    sim::ClosedLoop loop(model, s, *cc.controller);
    loop.reset();
    g_allocations = 0;
    g_counting = true;
    std::size_t steps = 0;
    while (loop.step()) ++steps;
    g_counting = false;
    EXPECT_FALSE(loop.failed()) << GetParam() << " " << preset;
    EXPECT_EQ(g_allocations.load(), 0) << GetParam() << " " << preset << ": allocations during " << steps << " steps";
    // A second run after reset() allocates nothing either (fuzzylite's vectors keep their capacity).
    loop.reset();
    g_counting = true;
    while (loop.step()) {
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << GetParam() << " " << preset << " (second run)";
  }
  g_counting = true;
  auto* probe = new int(3);
  g_counting = false;
  delete probe;
  EXPECT_EQ(g_allocations.load(), 1);  // the counter counts
}

INSTANTIATE_TEST_SUITE_P(Baselines1, NoAllocation, ::testing::Values("pid", "fuzzy", "fsmc"));
