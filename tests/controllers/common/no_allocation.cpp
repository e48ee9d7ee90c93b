// compute() of the controller named by IPBENCH_TEST_CONTROLLER allocates nothing: global operator new is counted
// while the impulse_1N closed loop steps (its own binary, so nothing else is affected by the replacement).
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

TEST(NoAllocation, ClosedLoopStepsAllocateNothing) {
  for (const std::string preset : {"paper", "ctms"}) {
    sim::ScenarioOverrides o;
    o.preset = preset;
    o.controllers = {IPBENCH_TEST_CONTROLLER};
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
    EXPECT_FALSE(loop.failed()) << preset;
    EXPECT_GT(steps, 1000u) << preset;
    EXPECT_EQ(g_allocations.load(), 0) << IPBENCH_TEST_CONTROLLER << " on " << preset << ": allocations during "
                                       << steps << " steps";
  }
  g_counting = true;
  auto* probe = new int(3);
  g_counting = false;
  delete probe;
  EXPECT_EQ(g_allocations.load(), 1);
}
