// compute() of the controller named by IPBENCH_TEST_CONTROLLER allocates nothing: operator new and malloc & co. are
// counted while the impulse_1N closed loop steps (its own binary, so nothing else is affected by the replacement).
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "controllers/registry.hpp"
#include "sim/app.hpp"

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
    test::start_counting_allocations();
    std::size_t steps = 0;
    while (loop.step()) ++steps;
    const long allocations = test::stop_counting_allocations();
    EXPECT_FALSE(loop.failed()) << preset;
    EXPECT_GT(steps, 1000u) << preset;
    EXPECT_EQ(allocations, 0) << IPBENCH_TEST_CONTROLLER << " on " << preset << ": allocations during " << steps
                              << " steps";
  }
  test::start_counting_allocations();
  // A direct call: a new-expression paired with delete may be elided by the compiler.
  void* probe = ::operator new(sizeof(int));
  const long probe_allocations = test::stop_counting_allocations();
  ::operator delete(probe);
  EXPECT_EQ(probe_allocations, 1);  // the counter counts
}
