// Cost of the closed loop against the raw physics: mj_step alone versus one full closed-loop step
// (plant step + sensor noise + controller + disturbance + logging) on the same model, integrator and time step.
// Prints the ratios measured in this run at the end.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>

#include "host/catalog.hpp"
#include "commands/commands.hpp"

using namespace ipbench;

namespace {

sim::Scenario bench_scenario(double control_period_s) {
  sim::ScenarioOverrides o;
  o.set = {"control.period_s=" + std::to_string(control_period_s), "duration_s=5"};
  o.controllers = {"lqr"};
  return sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o);
}

void BM_RawMjStep(benchmark::State& state) {
  const engine::Experiment ex = engine::Experiment::plant_only(bench_scenario(0.001));
  const plant::CartPoleModel& model = ex.model();
  plant::CartPoleData data(model);
  // Start off the equilibrium: at exactly zero MuJoCo takes fast paths (unit quaternions need no
  // normalization), which would make the raw step unrepresentatively cheap. The uncontrolled pole falls for
  // 1 s from 0.05 rad, so every step sees a generic state, as in the closed loop.
  const std::array<double, 4> start{0.0, 0.0, 0.05, 0.0};
  const std::size_t steps = static_cast<std::size_t>(1.0 / model.timestep_s());
  data.reset(start);
  std::size_t k = 0;
  for (auto _ : state) {
    data.set_cart_force(0.0);
    benchmark::DoNotOptimize(data.step());
    if (++k == steps) {
      data.reset(start);
      k = 0;
    }
  }
}

void closed_loop(benchmark::State& state, double control_period_s) {
  engine::Experiment ex = host::prepare_experiment(bench_scenario(control_period_s));
  sim::ClosedLoop loop(ex.model(), ex.scenario(), *ex.controller(0).controller);
  loop.reset();
  for (auto _ : state) {
    if (!loop.step()) loop.reset();
  }
}
void BM_ClosedLoopStep_LqrEveryStep(benchmark::State& state) { closed_loop(state, 0.001); }
void BM_ClosedLoopStep_LqrDefaultPeriod(benchmark::State& state) { closed_loop(state, 0.01); }

BENCHMARK(BM_RawMjStep);
BENCHMARK(BM_ClosedLoopStep_LqrEveryStep);
BENCHMARK(BM_ClosedLoopStep_LqrDefaultPeriod);

// Console output plus a record of each benchmark's time per iteration, for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) times[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> times;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto raw = reporter.times.find("BM_RawMjStep");
  if (raw != reporter.times.end() && raw->second > 0) {
    for (const auto& [name, t] : reporter.times)
      if (name != raw->first) std::printf("ratio %s / BM_RawMjStep = %.3f\n", name.c_str(), t / raw->second);
  }
  benchmark::Shutdown();
  return 0;
}
