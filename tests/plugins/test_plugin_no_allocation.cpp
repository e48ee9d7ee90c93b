// compute() through the plugin adapter allocates nothing: the host fills a preallocated POD step input and the C++
// SDK's glue copies six scalars and pointers. Counts heap allocations (operator new, malloc & co.) while whole runs
// step with the C plugin and with the C++ example plugin.
#include <gtest/gtest.h>

#include <string>

#include "alloc_counter.hpp"
#include "host/catalog.hpp"
#include "sim/simulation.hpp"

using namespace ipbench;

namespace {

long allocations_while_stepping(const std::string& plugin, const std::string& controller, bool* failed) {
  sim::ScenarioOverrides o;
  o.controllers = {controller};
  o.set = {"control.reference_preview_s=0.5"};  // the preview pointer crosses too
  const engine::Experiment ex =
      host::load_experiment(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o, {plugin});
  sim::ClosedLoop loop(ex.model(), ex.scenario(), *ex.controller(0).controller);
  loop.reset();
  test::start_counting_allocations();
  while (loop.step()) {
  }
  const long allocations = test::stop_counting_allocations();
  *failed = loop.failed();
  return allocations;
}

}  // namespace

TEST(PluginNoAllocation, ClosedLoopStepWithTheCPluginAllocatesNothing) {
  bool failed = true;
  EXPECT_EQ(allocations_while_stepping(C_PLUGIN, "pole_placement_c", &failed), 0);
  EXPECT_FALSE(failed);
}

TEST(PluginNoAllocation, ClosedLoopStepWithTheCppExamplePluginAllocatesNothing) {
  bool failed = true;
  EXPECT_EQ(allocations_while_stepping(EXAMPLE_PLUGIN, "pole_placement", &failed), 0);
  EXPECT_FALSE(failed);
}
