// compute() of pid, fuzzy (fuzzylite inference) and fsmc (fuzzylite scheduler) allocates nothing: operator new
// and malloc & co. are counted while the closed loop steps through a pulse, noise and saturation.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "experiment.hpp"

using namespace ipbench;

class NoAllocation : public ::testing::TestWithParam<const char*> {};

TEST_P(NoAllocation, ClosedLoopStepsAllocateNothing) {
  for (const std::string preset : {"paper", "ctms"}) {
    sim::ScenarioOverrides o;
    o.preset = preset;
    o.controllers = {GetParam()};
    // Two pulses that drive u into the limit exercise the anti-windup, the switching term and the saturated rules.
    o.set = {std::string("control.u_max=") + (preset == "paper" ? "1.0" : "2.0"),
             "disturbances=[{type: pulse, start_s: 0.5, duration_s: 0.1, amplitude_N: 1.0}, "
             "{type: pulse, start_s: 2.0, duration_s: 0.1, amplitude_N: -1.5}]"};
    const auto ex = test::prepare_file(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o);
    sim::ClosedLoop loop(ex->model(), ex->scenario(), *ex->controller(0).controller);
    loop.reset();
    test::start_counting_allocations();
    std::size_t steps = 0;
    while (loop.step()) ++steps;
    const long allocations = test::stop_counting_allocations();
    EXPECT_FALSE(loop.failed()) << GetParam() << " " << preset;
    EXPECT_EQ(allocations, 0) << GetParam() << " " << preset << ": allocations during " << steps << " steps";
    // A second run after reset() allocates nothing either (fuzzylite's vectors keep their capacity).
    loop.reset();
    test::start_counting_allocations();
    while (loop.step()) {
    }
    EXPECT_EQ(test::stop_counting_allocations(), 0) << GetParam() << " " << preset << " (second run)";
  }
  test::start_counting_allocations();
  // A direct call: a new-expression paired with delete may be elided by the compiler.
  void* probe = ::operator new(sizeof(int));
  const long probe_allocations = test::stop_counting_allocations();
  ::operator delete(probe);
  EXPECT_EQ(probe_allocations, 1);  // the counter counts
}

INSTANTIATE_TEST_SUITE_P(Baselines1, NoAllocation, ::testing::Values("pid", "fuzzy", "fsmc"));
