// Step cost of the pid, fuzzy and fsmc baselines (lqr for reference): one compute() call on noisy measurements
// of a moving state, and one full closed-loop physics step (MuJoCo + noise + controller every 10th step) on
// scenarios/impulse_1N.yaml, per plant preset.
#include <benchmark/benchmark.h>

#include <random>

#include "host/catalog.hpp"
#include "commands/commands.hpp"

using namespace ipbench;

namespace {

sim::Scenario scenario(const std::string& controller, const std::string& preset) {
  sim::ScenarioOverrides o;
  o.preset = preset;
  o.controllers = {controller};
  return sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o);
}

// compute() alone, fed a decaying oscillation plus 1 % noise so every rule region and filter state is visited.
void compute_cost(benchmark::State& state, const std::string& controller, const std::string& preset) {
  engine::Experiment ex = host::prepare_experiment(scenario(controller, preset));
  engine::ConfiguredController& cc = ex.controller(0);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  constexpr int kSamples = 1000;
  std::vector<double> ys(2 * kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const double t = 0.01 * k, a = std::exp(-t) * std::cos(6.0 * t);
    ys[2 * k] = 0.02 * a + 0.001 * n(rng);
    ys[2 * k + 1] = 0.01 * a + 0.0005 * n(rng);
  }
  StepInput in;
  in.num_outputs = 2;
  double u = 0.0;
  int k = 0;
  for (auto _ : state) {
    in.y = &ys[2 * k];
    benchmark::DoNotOptimize(cc.controller->compute(in, u));
    benchmark::DoNotOptimize(u);
    if (++k == kSamples) {
      k = 0;
      cc.controller->reset();
    }
  }
}

void closed_loop_step(benchmark::State& state, const std::string& controller, const std::string& preset) {
  engine::Experiment ex = host::prepare_experiment(scenario(controller, preset));
  engine::ConfiguredController& cc = ex.controller(0);
  sim::ClosedLoop loop(ex.model(), ex.scenario(), *cc.controller);
  loop.reset();
  for (auto _ : state)
    if (!loop.step()) loop.reset();
}

void register_all() {
  for (const char* c : {"lqr", "pid", "fuzzy", "fsmc"})
    for (const char* p : {"paper", "ctms"}) {
      benchmark::RegisterBenchmark((std::string("BM_Compute/") + c + "/" + p).c_str(),
                                   [c, p](benchmark::State& st) { compute_cost(st, c, p); });
      benchmark::RegisterBenchmark((std::string("BM_ClosedLoopStep/") + c + "/" + p).c_str(),
                                   [c, p](benchmark::State& st) { closed_loop_step(st, c, p); });
    }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
