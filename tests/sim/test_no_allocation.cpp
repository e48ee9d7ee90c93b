// The per-step path allocates nothing: count global operator new calls while stepping the closed loop.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "controllers/registry.hpp"
#include "sim/app.hpp"
#include "test_helpers.hpp"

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

namespace {
// Steps a configured closed loop to its end while counting allocations.
long allocations_while_stepping(const sim::Scenario& s, const std::string& type, const std::vector<std::string>& sets,
                                bool* failed) {
  const plant::CartPoleModel model = sim::load_plant(s);
  YAML::Node block = sets.empty() ? YAML::Node() : YAML::Load(sets.front());
  sim::ControllerEntry e{type, type, block};
  auto cc = sim::configure_controller(s, e, builtin_controllers(), sim::make_context(s, model));
  sim::ClosedLoop loop(model, s, *cc.controller);
  loop.reset();
  g_allocations = 0;
  g_counting = true;
  while (loop.step()) {
  }
  g_counting = false;
  *failed = loop.failed();
  return g_allocations.load();
}
}  // namespace

TEST(NoAllocation, ClosedLoopStepWithKfmpcAllocatesNothing) {
  // A square-wave reference (evaluated each tick) on top of the 1 N pulse.
  sim::ScenarioOverrides o;
  o.set = {"reference={type: square, amplitude_m: 0.1, frequency_Hz: 0.5, start_s: 0.2}"};
  const sim::Scenario s = ipbench::test::scenario_from(ipbench::test::kImpulseYaml, o);
  bool failed = true;
  EXPECT_EQ(allocations_while_stepping(s, "kfmpc", {}, &failed), 0) << "unconstrained";
  EXPECT_FALSE(failed);
  // Bounds that bind on the paper plant's 1 N pulse, with future constraint times so the QP has a real active set.
  const sim::Scenario plain = ipbench::test::scenario_from(ipbench::test::kImpulseYaml);
  const std::string constrained =
      "{constraints: {enabled: true, u_max_N: 0.7, du_max_Nps: 6, points_s: [0, 0.1, 0.2, 0.4]}}";
  EXPECT_EQ(allocations_while_stepping(plain, "kfmpc", {constrained}, &failed), 0) << "constrained";
  EXPECT_FALSE(failed);
}

TEST(NoAllocation, ClosedLoopStepWithLqrAndKalmanAllocatesNothing) {
  sim::ScenarioOverrides o;
  o.set = {"disturbances=[{type: pulse, start_s: 0.1, duration_s: 0.1, amplitude_N: 1.0}, "
           "{type: stochastic, intensity_N2ps: 0.01}, {type: impulse, time_s: 0.3, impulse_Ns: 0.01}]"};
  const sim::Scenario s = ipbench::test::scenario_from(ipbench::test::kImpulseYaml, o);
  const plant::CartPoleModel model = sim::load_plant(s);
  sim::ControllerEntry e{"lqr", "lqr", YAML::Node()};
  auto cc = sim::configure_controller(s, e, builtin_controllers(), sim::make_context(s, model));
  sim::ClosedLoop loop(model, s, *cc.controller);
  loop.reset();
  g_allocations = 0;
  g_counting = true;
  std::size_t steps = 0;
  while (loop.step()) ++steps;
  g_counting = false;
  EXPECT_EQ(steps + 1, loop.total_steps());
  EXPECT_FALSE(loop.failed());
  EXPECT_EQ(g_allocations.load(), 0) << "allocations during " << steps << " closed-loop steps";
  // The counter works: an allocation outside the loop is seen.
  g_counting = true;
  auto* probe = new int(3);
  g_counting = false;
  delete probe;
  EXPECT_EQ(g_allocations.load(), 1);
}
