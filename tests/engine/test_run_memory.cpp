// The harness's memory for a run (its trace and metrics, sim::run_memory_bytes) is not the controller's: a run whose
// trace outgrows control.worker_memory_MiB runs in a worker whose limit grows by the run's grant, while a controller
// that allocates more than its own worker_memory_MiB beside that big trace still runs out of memory.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "engine/controller_runs.hpp"
#include "engine/process_pool.hpp"
#include "experiment.hpp"
#include "sim/simulation.hpp"

using namespace ipbench;

namespace {

// 1200 s at a 2 ms physics step (Euler, so that 600,000 steps take about 3 s) with all four outputs: 600,000 rows of 12
// columns, 247 MiB of harness memory (sim::run_memory_bytes; the trace alone is 55 MiB, and finish() copies it), beside
// a controller budget of 64 MiB.
const std::string kLong =
    "name: long\nduration_s: 1200\nplant: {preset: paper, timestep_s: 0.002, integrator: Euler}\n"
    "control: {period_s: 0.01, worker_memory_MiB: 64}\n"
    "sensors: {outputs: [x, x_dot, theta, theta_dot], noise_percent: 1}\n"
    "disturbances: [{type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}]\ncontrollers: {lqr: {}}\n";

engine::IsolationOptions quiet_isolation(const sim::Scenario& s) {
  engine::IsolationOptions iso = engine::isolation_for(s, engine::Isolation::process);
  static std::ostringstream sink;
  iso.worker_output = &sink;
  return iso;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Takes `mib` MiB of touched memory in its first compute(), then gives up at t = 0.1 s (controller_failed): so a run
// that ends controller_failed got its memory, one that ends controller_out_of_memory did not.
class Hoarder final : public Controller {
 public:
  explicit Hoarder(std::size_t mib) : bytes_(mib << 20) {}
  void configure(ConfigBlock&, const ControllerContext&) override {}
  void reset() override { held_.reset(); }
  StepStatus compute(const StepInput& in, double& u) override {
    u = 0.0;
    if (!held_) {
      held_.reset(new char[bytes_]);
      std::memset(held_.get(), 1, bytes_);
    }
    return in.t_s < 0.1 ? StepStatus::ok : StepStatus::failed;
  }
  DesignReport design_report() const override { return {}; }

 private:
  std::size_t bytes_;
  std::unique_ptr<char[]> held_;
};

// Runs a Hoarder of each size on the scenario of ex, one item each, in workers.
std::vector<sim::RunResult> hoard(const std::shared_ptr<engine::Experiment>& ex, const std::vector<std::size_t>& mib) {
  return engine::map_contained<sim::RunResult>(
      mib.size(),
      [&](std::size_t i) {
        Hoarder h(mib[i]);
        return engine::Experiment::run(h, ex->scenario(), ex->model());
      },
      engine::run_codec(), {.jobs = 1}, quiet_isolation(ex->scenario()));
}

}  // namespace

TEST(RunMemory, ARunWhoseTraceOutgrowsTheControllersBudgetRunsInAWorker) {
  const auto ex = test::prepare_yaml(kLong, "long.yaml");
  const double harness_MiB = static_cast<double>(sim::run_memory_bytes(ex->scenario())) / 1048576.0;
  std::printf("harness memory of the run: %.1f MiB (control.worker_memory_MiB = 64)\n", harness_MiB);
  EXPECT_GT(harness_MiB, 150.0);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<sim::RunResult> runs = engine::map_contained<sim::RunResult>(
      1, [&](std::size_t) { return ex->run(0); }, engine::run_codec(), {.jobs = 1}, quiet_isolation(ex->scenario()));
  std::printf("the isolated run took %.2f s\n", seconds_since(t0));
  ASSERT_EQ(runs.size(), 1u);
  const sim::RunResult& r = runs[0];
  EXPECT_EQ(r.failure, sim::FailureReason::none) << sim::failure_reason_name(r.failure) << ": " << r.failure_detail;
  ASSERT_EQ(r.rows, 600000u);  // every row: the run reached duration_s
  ASSERT_EQ(r.columns.size(), 12u);
  ASSERT_EQ(r.data.size(), r.rows * r.columns.size());
  EXPECT_NEAR(r.data[(r.rows - 1) * r.columns.size()], 1199.998, 1e-9);  // t of the last row
}

TEST(RunMemory, BesideABigTraceTheControllerStillHasExactlyItsOwnBudget) {
#ifdef IPBENCH_SANITIZED
  GTEST_SKIP() << "no address-space limit under the address sanitizer";
#endif
  // The same 247 MiB grant, a controller that pushes u = 0 on a pole at rest (nothing disturbs it).
  sim::ScenarioOverrides o;
  o.set = {"disturbances=[]", "sensors.noise_percent=0"};
  const auto ex = test::prepare_yaml(kLong, "long.yaml", o);
  // 40 MiB fits its 64 MiB; 96 MiB does not, although the harness's grant (247 MiB) is mostly not yet used while
  // the controller runs: the loop holds that part back, so the grant does not lift the controller's limit.
  const std::vector<sim::RunResult> runs = hoard(ex, {40, 96, 40});
  ASSERT_EQ(runs.size(), 3u);
  for (std::size_t i : {0u, 2u})
    EXPECT_EQ(runs[i].failure, sim::FailureReason::controller_failed)
        << i << ": " << sim::failure_reason_name(runs[i].failure) << ": " << runs[i].failure_detail;
  EXPECT_EQ(runs[1].failure, sim::FailureReason::controller_out_of_memory)
      << sim::failure_reason_name(runs[1].failure) << ": " << runs[1].failure_detail;
  EXPECT_NE(runs[1].failure_detail.find("bad_alloc"), std::string::npos) << runs[1].failure_detail;
  // Without the big trace the same budget holds: 96 MiB is over 64 MiB in a short run too.
  o.set.push_back("duration_s=6");
  const std::vector<sim::RunResult> short_runs = hoard(test::prepare_yaml(kLong, "long.yaml", o), {40, 96});
  EXPECT_EQ(short_runs[0].failure, sim::FailureReason::controller_failed) << short_runs[0].failure_detail;
  EXPECT_EQ(short_runs[1].failure, sim::FailureReason::controller_out_of_memory) << short_runs[1].failure_detail;
}
