// The per-step path allocates nothing: count global operator new calls while stepping the closed loop.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "experiment.hpp"
#include "test_helpers.hpp"

using namespace ipbench;

namespace {
// Steps a configured closed loop to its end while counting allocations.
long allocations_while_stepping(const sim::Scenario& s, const std::string& type, const std::vector<std::string>& sets,
                                bool* failed) {
  sim::Scenario with_controller = s;
  with_controller.controllers = {sim::ControllerEntry{type, type, sets.empty() ? YAML::Node() : YAML::Load(sets.front())}};
  const engine::Experiment ex = app::prepare_experiment(std::move(with_controller));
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
  // Reference preview (the runner fills r(t + k T) each tick), unconstrained and constrained.
  sim::ScenarioOverrides p = o;
  p.set.push_back("control.reference_preview_s=2");
  const sim::Scenario with_preview = ipbench::test::scenario_from(ipbench::test::kImpulseYaml, p);
  EXPECT_EQ(allocations_while_stepping(with_preview, "kfmpc", {"{reference_preview: true}"}, &failed), 0) << "preview";
  EXPECT_FALSE(failed);
  const std::string constrained_preview =
      "{reference_preview: true, constraints: {enabled: true, u_max_N: 0.7, du_max_Nps: 6, points_s: [0, 0.1]}}";
  EXPECT_EQ(allocations_while_stepping(with_preview, "kfmpc", {constrained_preview}, &failed), 0)
      << "constrained preview";
  EXPECT_FALSE(failed);
}

TEST(NoAllocation, ClosedLoopStepWithLqrAndKalmanAllocatesNothing) {
  sim::ScenarioOverrides o;
  o.set = {"disturbances=[{type: pulse, start_s: 0.1, duration_s: 0.1, amplitude_N: 1.0}, "
           "{type: stochastic, intensity_N2ps: 0.01}, {type: impulse, time_s: 0.3, impulse_Ns: 0.01}]"};
  const sim::Scenario s = ipbench::test::scenario_from(ipbench::test::kImpulseYaml, o);
  sim::Scenario with_lqr = s;
  with_lqr.controllers = {sim::ControllerEntry{"lqr", "lqr", YAML::Node()}};
  const engine::Experiment ex = app::prepare_experiment(std::move(with_lqr));
  sim::ClosedLoop loop(ex.model(), ex.scenario(), *ex.controller(0).controller);
  loop.reset();
  test::start_counting_allocations();
  std::size_t steps = 0;
  while (loop.step()) ++steps;
  const long allocations = test::stop_counting_allocations();
  EXPECT_EQ(steps + 1, loop.total_steps());
  EXPECT_FALSE(loop.failed());
  EXPECT_EQ(allocations, 0) << "allocations during " << steps << " closed-loop steps";
  // The counter works: an allocation outside the loop is seen.
  test::start_counting_allocations();
  // A direct call: a new-expression paired with delete may be elided by the compiler.
  void* probe = ::operator new(sizeof(int));
  const long probe_allocations = test::stop_counting_allocations();
  ::operator delete(probe);
  EXPECT_EQ(probe_allocations, 1);
}
