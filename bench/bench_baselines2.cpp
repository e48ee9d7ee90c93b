// Step cost of the hinf, smc and blqg baselines (lqr alongside for reference): one controller compute() call alone,
// and one full closed-loop physics step (plant + noise + controller every control period + disturbance + logging)
// on scenarios/impulse_1N.yaml at its default control period.
#include <benchmark/benchmark.h>

#include <string>

#include "host/catalog.hpp"
#include "commands/commands.hpp"

using namespace ipbench;

namespace {

sim::Scenario scenario_for(const std::string& controller) {
  sim::ScenarioOverrides o;
  o.controllers = {controller};
  o.set = {"duration_s=5"};
  return sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o);
}

void compute_only(benchmark::State& state, const std::string& controller) {
  engine::Experiment ex = host::prepare_experiment(scenario_for(controller));
  engine::ConfiguredController& cc = ex.controller(0);
  cc.controller->reset();
  // A measurement that moves a little every call, so no branch or estimator settles into a fixed point.
  double y[2] = {0.001, 0.002};
  StepInput in;
  in.y = y;
  in.num_outputs = 2;
  double u = 0.0;
  long k = 0;
  for (auto _ : state) {
    y[1] = 0.002 * ((k & 63) - 32) / 32.0;
    in.t_s = 0.01 * static_cast<double>(k++);
    benchmark::DoNotOptimize(cc.controller->compute(in, u));
    benchmark::DoNotOptimize(u);
    if ((k & 1023) == 0) cc.controller->reset();
  }
}

void closed_loop(benchmark::State& state, const std::string& controller) {
  engine::Experiment ex = host::prepare_experiment(scenario_for(controller));
  engine::ConfiguredController& cc = ex.controller(0);
  sim::ClosedLoop loop(ex.model(), ex.scenario(), *cc.controller);
  loop.reset();
  for (auto _ : state) {
    if (!loop.step()) loop.reset();
  }
}

}  // namespace

BENCHMARK_CAPTURE(compute_only, lqr, std::string("lqr"));
BENCHMARK_CAPTURE(compute_only, hinf, std::string("hinf"));
BENCHMARK_CAPTURE(compute_only, smc, std::string("smc"));
BENCHMARK_CAPTURE(compute_only, blqg, std::string("blqg"));
BENCHMARK_CAPTURE(closed_loop, lqr, std::string("lqr"));
BENCHMARK_CAPTURE(closed_loop, hinf, std::string("hinf"));
BENCHMARK_CAPTURE(closed_loop, smc, std::string("smc"));
BENCHMARK_CAPTURE(closed_loop, blqg, std::string("blqg"));

BENCHMARK_MAIN();
