// What a study's work item costs against the physics it simulates: one sweep item (scenario, controller, seed) run
// through the study engine (process isolation, 1 worker: fork, hand-over, result codec, journal) against raw
// mj_step for the same simulated time (the item's episode: 6 s at 1 ms, RK4). Items of one point share the worker's
// loaded model and configured controller, as in `ipbench sweep`. Prints the ratio measured in this run.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "engine/controller_runs.hpp"
#include "host/catalog.hpp"
#include "study/study.hpp"
#include "sweep/sweep.hpp"

using namespace ipbench;
namespace fs = std::filesystem;

namespace {

const std::string kScenario = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml";
constexpr int kSeeds = 16;

// Raw physics of one episode of the item's scenario: duration / timestep calls of mj_step (RK4), nothing else.
void BM_RawMjStepEpisode(benchmark::State& state) {
  sim::ScenarioOverrides o;
  o.controllers = {"lqr"};
  o.preset = "ctms";
  const engine::Experiment ex = engine::Experiment::plant_only(sim::load_scenario(kScenario, o));
  const plant::CartPoleModel& model = ex.model();
  plant::CartPoleData data(model);
  const std::size_t steps = static_cast<std::size_t>(ex.scenario().duration_s / model.timestep_s() + 0.5);
  // Off the equilibrium, as in the closed loop (at exactly zero MuJoCo takes fast paths).
  const std::array<double, 4> start{0.0, 0.0, 0.01, 0.0};
  for (auto _ : state) {
    data.reset(start);
    for (std::size_t k = 0; k < steps; ++k) {
      data.set_cart_force(0.0);
      benchmark::DoNotOptimize(data.step());
    }
  }
}

// kSeeds items of one sweep point (lqr, ctms): time per item.
void sweep_items(benchmark::State& state, engine::Isolation isolation) {
  const fs::path dir = fs::temp_directory_path() / ("ipbench-bench-study-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string seeds;
  for (int k = 0; k < kSeeds; ++k) seeds += (k ? ", " : "") + std::to_string(100 + k);
  const fs::path file = dir / "items.yaml";
  std::ofstream(file) << "base_scenario: " << kScenario << "\npreset: ctms\ncontrollers: [lqr]\nseeds: [" << seeds
                      << "]\naxes:\n  sensors.noise_percent: [1]\n";
  const sweep::SweepPlan plan = sweep::make_plan(sweep::load_sweep(file.string()));
  study::StudyKey key;
  key.kind = "bench";
  key.spec = plan.spec.resolved_yaml;
  const std::vector<std::string> ids = sweep::item_ids(plan);
  study::RunOptions ro;
  ro.work = {.jobs = 1, .unit = "items", .progress = nullptr};
  ro.isolation = engine::isolation_for(sim::load_scenario(plan.spec.base_scenario, sweep::item_overrides(plan, plan.items[0])),
                                       isolation);
  ro.journal = dir / "journal.jsonl";
  for (auto _ : state) {
    const study::Records r = study::run_study(key, ids, [&](std::size_t i) { return sweep::run_item(plan, plan.items[i], {}); }, ro);
    if (r.size() != ids.size()) state.SkipWithError("missing items");
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(ids.size()));
  fs::remove_all(dir);
}
void BM_SweepItemsProcessIsolation(benchmark::State& state) { sweep_items(state, engine::Isolation::process); }
void BM_SweepItemsThreads(benchmark::State& state) { sweep_items(state, engine::Isolation::none); }

BENCHMARK(BM_RawMjStepEpisode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepItemsProcessIsolation)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SweepItemsThreads)->Unit(benchmark::kMillisecond)->Iterations(3);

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
  double raw_ms = 0.0;
  for (const auto& [name, t] : reporter.times)
    if (name.rfind("BM_RawMjStepEpisode", 0) == 0) raw_ms = t;
  if (raw_ms > 0)
    for (const auto& [name, t] : reporter.times)
      if (name.rfind("BM_SweepItems", 0) == 0)
        std::printf("ratio %s per item / BM_RawMjStepEpisode = %.3f (%d items of 6 s per iteration)\n", name.c_str(),
                    t / kSeeds / raw_ms, kSeeds);
  benchmark::Shutdown();
  return 0;
}
