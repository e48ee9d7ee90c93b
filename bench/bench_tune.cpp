// What `ipbench tune` adds to the episodes it simulates, per candidate: the optimizer (pagmo CMA-ES, one generation
// of 12 candidates on a free objective of the controller's dimension) and the candidate's block and design
// (with_values + configure), against the candidate's episodes (one per tuning seed). Prints, measured in this run,
// the overhead per controller: (optimizer + block and design) / episodes (the target: under 5 %). The
// whole optimizer run per episode is printed too; it is faster than an episode of the defaults because failing
// candidates end their episodes early.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "host/catalog.hpp"
#include "tune/tune.hpp"

using namespace ipbench;

namespace {

constexpr int kBudget = 48;  // 2 generations of 12 candidates on the 2 default tuning seeds

engine::Experiment experiment(const std::string& controller) {
  sim::ScenarioOverrides o;
  o.preset = "ctms";
  o.controllers = {controller};
  o.set = {"tuning.budget_episodes=" + std::to_string(kBudget)};
  return host::prepare_experiment(sim::load_scenario(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o),
                                 {}, engine::ConfigureWhen::later);
}

void BM_Episode(benchmark::State& state, const std::string& controller) {
  const engine::Experiment ex = experiment(controller);
  const tune::TuningSpec spec = tune::tuning_spec(ex.scenario(), {});
  std::vector<sim::Scenario> episodes;
  for (auto seed : spec.seeds) episodes.push_back(tune::with_seed(ex.scenario(), seed));
  engine::ConfiguredController cc = ex.configure(ex.scenario().controllers.at(0));
  std::size_t k = 0;
  for (auto _ : state) {
    const sim::Scenario& s = episodes[k++ % episodes.size()];
    benchmark::DoNotOptimize(tune::score_episode(engine::Experiment::run(*cc.controller, s, ex.model()), s, spec.cost));
  }
}

void BM_TuningPerEpisode(benchmark::State& state, const std::string& controller) {
  const engine::Experiment ex = experiment(controller);
  const tune::TuningSpec spec = tune::tuning_spec(ex.scenario(), {});
  const tune::TuneTarget target = tune::make_target(ex, ex.scenario().controllers.at(0));
  const tune::EpisodeSet episodes = tune::make_episodes(ex, spec, [](const std::vector<std::string>&) -> sim::Scenario {
    throw std::logic_error("no Monte Carlo plants in this benchmark");
  });
  for (auto _ : state) benchmark::DoNotOptimize(tune::optimize(ex, target, spec, episodes.tuning, 0, tune::RunKind{}));
  state.counters["episodes"] = spec.episodes_used();
}

// The optimizer alone: CMA-ES on the unit box of the controller's tunables with a free objective.
struct FreeProblem {
  std::size_t dimension = 1;
  pagmo::vector_double fitness(const pagmo::vector_double& u) const {
    double f = 0.0;
    for (double v : u) f += (v - 0.3) * (v - 0.3);
    return {f};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, 0.0), pagmo::vector_double(dimension, 1.0)};
  }
};

void BM_OptimizerPerCandidate(benchmark::State& state, const std::string& controller) {
  const engine::Experiment ex = experiment(controller);
  const tune::TuneTarget target = tune::make_target(ex, ex.scenario().controllers.at(0));
  const tune::TuningSpec spec = tune::tuning_spec(ex.scenario(), {});
  pagmo::population pop{pagmo::problem{FreeProblem{target.tunables.size()}}, static_cast<pagmo::population::size_type>(spec.population), 1u};
  pagmo::algorithm algo{pagmo::cmaes(1u, -1, -1, -1, -1, spec.step_size, 0.0, 0.0, true, true, 1u)};
  for (auto _ : state) pop = algo.evolve(pop);
  state.counters["episodes"] = spec.population;  // per candidate: divided by the population below
}

void BM_CandidateBlockAndDesign(benchmark::State& state, const std::string& controller) {
  const engine::Experiment ex = experiment(controller);
  const tune::TuneTarget target = tune::make_target(ex, ex.scenario().controllers.at(0));
  for (auto _ : state) {
    const YAML::Node block = tune::with_values(target.base_block, target.tunables, target.default_values);
    benchmark::DoNotOptimize(ex.configure({target.entry.name, target.entry.type, block}));
  }
}

// Console output plus each benchmark's time per episode (or candidate) in seconds, for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        const auto it = r.counters.find("episodes");
        // In seconds, whatever unit the benchmark displays.
        times[r.benchmark_name()] = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) /
                                    (it == r.counters.end() ? 1.0 : it->second.value);
      }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> times;
};

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> controllers = {"lqr", "pid", "kfmpc"};
  for (const auto& c : controllers) {
    benchmark::RegisterBenchmark(("BM_Episode/" + c).c_str(), BM_Episode, c)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_OptimizerPerCandidate/" + c).c_str(), BM_OptimizerPerCandidate, c)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_CandidateBlockAndDesign/" + c).c_str(), BM_CandidateBlockAndDesign, c)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_TuningPerEpisode/" + c).c_str(), BM_TuningPerEpisode, c)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(2);
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double seeds = 2.0;  // episodes per candidate (the default tuning seeds, no Monte Carlo plants)
  for (const auto& c : controllers) {
    auto time = [&](const std::string& name) {
      const auto it = reporter.times.find(name);
      return it == reporter.times.end() ? 0.0 : it->second;
    };
    const double episode = time("BM_Episode/" + c), optimizer = time("BM_OptimizerPerCandidate/" + c),
                 design = time("BM_CandidateBlockAndDesign/" + c), run = time("BM_TuningPerEpisode/" + c + "/iterations:2");
    if (!(episode > 0)) continue;
    std::printf("%s: overhead per candidate (optimizer + block and design) / its %g episodes = %.2f %% "
                "(optimizer %.3f %%, block and design %.2f %%); whole run per episode / episode = %.3f\n",
                c.c_str(), seeds, 100.0 * (optimizer + design) / (seeds * episode), 100.0 * optimizer / (seeds * episode),
                100.0 * design / (seeds * episode), run / episode);
  }
  benchmark::Shutdown();
  return 0;
}
