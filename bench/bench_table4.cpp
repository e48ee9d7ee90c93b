// Wall time of the whole Table 4 regeneration per preset, with 1 and 2 workers, and the speed-up between them;
// and the cost of process isolation: the ctms table with 2 worker processes against 2 threads of this process
// (--isolation none), both measured in this run, twice each, interleaved. Usage: bench_table4
// [--benchmark_filter=...]; run from the repository root.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "commands/table4.hpp"

namespace {

void regenerate(benchmark::State& state, const std::string& preset, int jobs,
                ipbench::engine::Isolation isolation = ipbench::engine::Isolation::process) {
  ipbench::commands::Table4Options o;
  o.isolation = isolation;
  o.spec_path = std::string(IPBENCH_SOURCE_DIR) + "/scenarios/table4.yaml";
  o.presets = {preset};
  o.jobs = jobs;
  o.figures = false;
  o.out_dir = (std::filesystem::temp_directory_path() / "ipbench-bench-table4").string();
  for (auto _ : state) {
    std::ostringstream log;
    if (ipbench::commands::command_table4(o, log) != 0) state.SkipWithError("table4 failed");
  }
}

class SpeedupReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) times[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> times;
};

}  // namespace

BENCHMARK_CAPTURE(regenerate, paper_jobs1, std::string("paper"), 1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(regenerate, paper_jobs2, std::string("paper"), 2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(regenerate, ctms_jobs1, std::string("ctms"), 1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(regenerate, ctms_jobs2, std::string("ctms"), 2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
// Interleaved, so that a slow phase of the machine does not fall on one side only.
BENCHMARK_CAPTURE(regenerate, ctms_threads_a, std::string("ctms"), 2, ipbench::engine::Isolation::none)
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(regenerate, ctms_processes_a, std::string("ctms"), 2, ipbench::engine::Isolation::process)
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(regenerate, ctms_threads_b, std::string("ctms"), 2, ipbench::engine::Isolation::none)
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_CAPTURE(regenerate, ctms_processes_b, std::string("ctms"), 2, ipbench::engine::Isolation::process)
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  SpeedupReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const char* preset : {"paper", "ctms"}) {
    const std::string one = std::string("regenerate/") + preset + "_jobs1/iterations:1/real_time";
    const std::string two = std::string("regenerate/") + preset + "_jobs2/iterations:1/real_time";
    if (reporter.times.count(one) && reporter.times.count(two) && reporter.times[two] > 0)
      std::printf("speed-up %s, 1 -> 2 workers: %.2f x\n", preset, reporter.times[one] / reporter.times[two]);
  }
  auto t = [&](const std::string& name) {
    const auto it = reporter.times.find("regenerate/" + name + "/iterations:1/real_time");
    return it == reporter.times.end() ? 0.0 : it->second;
  };
  const double threads = t("ctms_threads_a") + t("ctms_threads_b"), processes = t("ctms_processes_a") + t("ctms_processes_b");
  if (threads > 0 && processes > 0)
    std::printf("process isolation, ctms with 2 workers: %.3f x the wall time of threads in one process\n",
                processes / threads);
  benchmark::Shutdown();
  return 0;
}
