// The per-step path allocates nothing: count heap allocations (operator new and malloc & co.) while stepping the loop.
#include <gtest/gtest.h>

#include <malloc.h>

#include <cstdlib>
#include <new>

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
  const engine::Experiment ex = host::prepare_experiment(std::move(with_controller));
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
      "{constraints: {enabled: true, u_max: 0.7, du_max_per_s: 6, points_s: [0, 0.1, 0.2, 0.4]}}";
  EXPECT_EQ(allocations_while_stepping(plain, "kfmpc", {constrained}, &failed), 0) << "constrained";
  EXPECT_FALSE(failed);
  // Reference preview (the runner fills r(t + k T) each tick), unconstrained and constrained.
  sim::ScenarioOverrides p = o;
  p.set.push_back("control.reference_preview_s=2");
  const sim::Scenario with_preview = ipbench::test::scenario_from(ipbench::test::kImpulseYaml, p);
  EXPECT_EQ(allocations_while_stepping(with_preview, "kfmpc", {"{reference_preview: true}"}, &failed), 0) << "preview";
  EXPECT_FALSE(failed);
  const std::string constrained_preview =
      "{reference_preview: true, constraints: {enabled: true, u_max: 0.7, du_max_per_s: 6, points_s: [0, 0.1]}}";
  EXPECT_EQ(allocations_while_stepping(with_preview, "kfmpc", {constrained_preview}, &failed), 0)
      << "constrained preview";
  EXPECT_FALSE(failed);
}

TEST(NoAllocation, ClosedLoopStepWithLqrAndKalmanAllocatesNothing) {
  sim::ScenarioOverrides o;
  o.set = {"disturbances=[{type: pulse, start_s: 0.1, duration_s: 0.1, amplitude_N: 1.0}, "
           "{type: stochastic, intensity_N2ps: 0.01}, {type: impulse, time_s: 0.3, impulse_Ns: 0.01}, "
           "{type: pulse_train, start_s: 0.5, rate_per_s: 4, amplitude_N: 0.3, width_min_s: 0.02, width_max_s: 0.4}]"};
  const sim::Scenario s = ipbench::test::scenario_from(ipbench::test::kImpulseYaml, o);
  sim::Scenario with_lqr = s;
  with_lqr.controllers = {sim::ControllerEntry{"lqr", "lqr", YAML::Node()}};
  const engine::Experiment ex = host::prepare_experiment(std::move(with_lqr));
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

TEST(NoAllocation, ClosedLoopStepThroughTheSignalChainAllocatesNothing) {
  // Everything between controller and plant on (docs/plants.md): jittered input delay, computation delay,
  // per-output measurement delay and quantization, with noise; the queue and history were sized at construction.
  sim::ScenarioOverrides o;
  o.set = {"control.input_delay_s=0.004", "control.input_delay_max_s=0.031", "control.computation_delay=true",
           "sensors.delay_s={x: 0.002, theta: 0.005}", "sensors.resolution={x: 0.0001, theta: 0.0015}",
           "control.actuator_lag_s=0.005"};
  const sim::Scenario s = ipbench::test::scenario_from(ipbench::test::kImpulseYaml, o);
  ASSERT_TRUE(s.input_chain.delayed());
  ASSERT_TRUE(s.input_chain.lagged());
  bool failed = true;
  EXPECT_EQ(allocations_while_stepping(s, "lqr", {}, &failed), 0);
  EXPECT_FALSE(failed);
  EXPECT_EQ(allocations_while_stepping(s, "pid", {}, &failed), 0) << "pid";
}

TEST(NoAllocation, ClosedLoopStepThroughAnMjcfActuatorAllocatesNothing) {
  // dm_control's cart-pole: u through its motor (ctrl), the pulse through qfrc_applied, theta from the upright qpos.
  sim::ScenarioOverrides o;
  o.controllers = {"lqr"};
  const sim::Scenario s = sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/dm_control_cartpole.yaml", o);
  ASSERT_TRUE(s.plant.actuator.has_value());
  bool failed = true;
  EXPECT_EQ(allocations_while_stepping(s, "lqr", {}, &failed), 0);
  EXPECT_FALSE(failed);
}

TEST(NoAllocation, ClosedLoopStepOnTheIp02WithLagPulseTrainAndMotorFactorsAllocatesNothing) {
  // The robustness keys of the plant side together on the voltage-driven preset: actuator lag on its volts, a random
  // pulse train (prepared before the run), a hotter, weaker motor.
  sim::ScenarioOverrides o;
  o.preset = "ip02";
  o.set = {"control.actuator_lag_s=0.004", "plant.motor_resistance_factor=1.2", "plant.motor_constant_factor=0.9",
           "disturbances=[{type: pulse_train, start_s: 0.2, rate_per_s: 3, amplitude_N: 0.5, width_min_s: 0.02, "
           "width_max_s: 0.1}]"};
  const sim::Scenario s = ipbench::test::scenario_from(ipbench::test::kImpulseYaml, o);
  ASSERT_FALSE(s.disturbances.items()[0].pulse_start_s.empty());
  bool failed = true;
  EXPECT_EQ(allocations_while_stepping(s, "lqr", {}, &failed), 0);
  EXPECT_FALSE(failed);
}

namespace {
// Hides a pointer from the optimiser, so a malloc/free pair around it cannot be elided.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

// Deliberately broken controllers: compute() allocates, the way a careless Eigen expression or a C call would.
class AllocatingController : public Controller {
 public:
  void configure(ConfigBlock&, const ControllerContext&) override {}
  void reset() override {}
  DesignReport design_report() const override { return {}; }
};

// A dynamic-size Eigen temporary: Eigen gets its storage from malloc, not from operator new.
class EigenTemporaryController : public AllocatingController {
 public:
  StepStatus compute(const StepInput& in, double& u_N) override {
    const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(in.y, in.num_outputs);
    escape(const_cast<double*>(y.data()));
    u_N = 0.0 * y.sum();
    return StepStatus::ok;
  }
};

// A direct C allocation.
class MallocController : public AllocatingController {
 public:
  StepStatus compute(const StepInput&, double& u_N) override {
    void* scratch = std::malloc(64);
    escape(scratch);
    std::free(scratch);
    u_N = 0.0;
    return StepStatus::ok;
  }
};

// Allocations counted while the closed loop steps `controller`, exactly as the no-allocation tests count them.
long allocations_of(Controller& controller, std::size_t* ticks) {
  const engine::Experiment ex = engine::Experiment::plant_only(ipbench::test::scenario_from(ipbench::test::kImpulseYaml));
  sim::ClosedLoop loop(ex.model(), ex.scenario(), controller);
  loop.reset();
  test::start_counting_allocations();
  *ticks = 0;
  while (loop.step()) ++*ticks;
  return test::stop_counting_allocations();
}

// A controller that allocates in compute() is seen by the loop the no-allocation tests run.
void expect_counted(Controller& c, const char* what) {
  std::size_t steps = 0;
  const long allocations = allocations_of(c, &steps);
  EXPECT_GT(steps, 0u) << what;
  EXPECT_GT(allocations, 0) << what << " in compute() went unseen";
}
}  // namespace

TEST(NoAllocation, CounterSeesAnEigenHeapTemporaryInCompute) {
  EigenTemporaryController c;
  expect_counted(c, "an Eigen::VectorXd temporary");
}

TEST(NoAllocation, CounterSeesMallocInCompute) {
  MallocController c;
  expect_counted(c, "a malloc");
}

TEST(NoAllocation, CounterSeesEachCAllocationFunctionAndAlignedNew) {
  // Through volatile function pointers, so the compiler cannot pair and drop the calls.
  void* (*volatile c_malloc)(std::size_t) = std::malloc;
  void* (*volatile c_calloc)(std::size_t, std::size_t) = std::calloc;
  void* (*volatile c_realloc)(void*, std::size_t) = std::realloc;
  void* (*volatile c_aligned_alloc)(std::size_t, std::size_t) = std::aligned_alloc;
  int (*volatile c_posix_memalign)(void**, std::size_t, std::size_t) = posix_memalign;
  void* (*volatile c_memalign)(std::size_t, std::size_t) = memalign;
  auto counted = [](auto&& allocate) {
    test::start_counting_allocations();
    void* p = allocate();
    const long n = test::stop_counting_allocations();
    std::free(p);
    return n;
  };
  EXPECT_EQ(counted([&] { return c_malloc(32); }), 1) << "malloc";
  EXPECT_EQ(counted([&] { return c_calloc(4, 8); }), 1) << "calloc";
  void* grown = c_malloc(8);
  EXPECT_EQ(counted([&] { return c_realloc(grown, 4096); }), 1) << "realloc";
  EXPECT_EQ(counted([&] { return c_aligned_alloc(64, 128); }), 1) << "aligned_alloc";
  EXPECT_EQ(counted([&] {
              void* p = nullptr;
              return c_posix_memalign(&p, 64, 128) == 0 ? p : nullptr;
            }),
            1)
      << "posix_memalign";
  EXPECT_EQ(counted([&] { return c_memalign(64, 128); }), 1) << "memalign";
  test::start_counting_allocations();
  void* aligned = ::operator new(128, std::align_val_t{64});
  const long aligned_new = test::stop_counting_allocations();
  ::operator delete(aligned, std::align_val_t{64});
  EXPECT_EQ(aligned_new, 1) << "aligned operator new";
}
