// compute() of the controller named by IPBENCH_TEST_CONTROLLER allocates nothing: operator new and malloc & co. are
// counted while the impulse_1N closed loop steps (its own binary, so nothing else is affected by the replacement).
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "experiment.hpp"

using namespace ipbench;

TEST(NoAllocation, ClosedLoopStepsAllocateNothing) {
  for (const std::string preset : {"paper", "ctms"}) {
    sim::ScenarioOverrides o;
    o.preset = preset;
    o.controllers = {IPBENCH_TEST_CONTROLLER};
    const auto ex = test::prepare_file(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o);
    sim::ClosedLoop loop(ex->model(), ex->scenario(), *ex->controller(0).controller);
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
