// Speed of `ipbench render`: frames per second painted by one worker (MuJoCo off-screen through OSMesa, pixel
// read-back, overlays, strip chart) for one 640x480 tile and for a 2x2 grid of them, and end to end (all workers,
// H.264 encoding included). Target: >= 60 frames/s for one 640x480 tile. Wall-clock rates (llvmpipe rasterises
// on threads of its own, which CPU time of the benchmark thread would not count).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <sstream>

#include "render/render.hpp"
#include "host/catalog.hpp"

namespace {

using namespace ipbench;

// The impulse_1N scenario on the ctms preset with n copies of its controller, each run once.
struct Fixture {
  std::shared_ptr<engine::Experiment> experiment;
  const sim::Scenario& scenario;
  const plant::CartPoleModel& model;
  std::vector<sim::RunResult> runs;
  static Fixture make(int n) {
    sim::ScenarioOverrides o;
    o.preset = "ctms";
    o.controllers = {"lqr"};
    auto ex = std::make_shared<engine::Experiment>(
        host::load_experiment(std::string(IPBENCH_SOURCE_DIR) + "/scenarios/impulse_1N.yaml", o));
    std::vector<sim::RunResult> runs(n, ex->run(0));
    return {ex, ex->scenario(), ex->model(), std::move(runs)};
  }
  render::VideoPlan plan(int chart_px, int jobs = 0) const {
    render::VideoOverrides ov;
    ov.size = "640x480";
    render::VideoOptions v = render::video_options(scenario, ov);
    v.chart_height_px = chart_px;
    v.jobs = jobs;
    std::vector<render::Track> tracks;
    for (std::size_t i = 0; i < runs.size(); ++i) tracks.push_back({"lqr_" + std::to_string(i), &runs[i]});
    return render::VideoPlan(scenario, model, v, tracks);
  }
};

const Fixture& fixture(int n) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& f = cache[n];
  if (!f) f = std::make_unique<Fixture>(Fixture::make(n));
  return *f;
}

// One worker painting frames: args = {tiles, chart height px}.
void BM_PaintFrames(benchmark::State& state) {
  const int tiles = static_cast<int>(state.range(0)), chart = static_cast<int>(state.range(1));
  const render::VideoPlan plan = fixture(tiles).plan(chart);
  render::FramePainter painter(plan);
  cv::Mat frame(plan.frame_size(), CV_8UC3);
  for (int k = 0; k < 10; ++k) painter.paint(k, frame);  // warm-up: shader compilation, caches
  int k = 0;
  for (auto _ : state) {
    painter.paint(k, frame);
    k = (k + 1) % plan.frame_count();
    benchmark::DoNotOptimize(frame.data);
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["tiles_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * tiles, benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(plan.frame_size().width) + "x" + std::to_string(plan.frame_size().height));
}
BENCHMARK(BM_PaintFrames)->ArgNames({"tiles", "chart_px"})->Args({1, 0})->Args({1, 160})->Args({4, 160})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

// A whole 6 s video (180 frames) with the worker pool and the H.264 encoder: args = {tiles, workers}.
void BM_WriteVideo(benchmark::State& state) {
  const int tiles = static_cast<int>(state.range(0)), jobs = static_cast<int>(state.range(1));
  const render::VideoPlan plan = fixture(tiles).plan(160, jobs);
  const std::string path = std::string(IPBENCH_BENCH_TMP) + "/bench_render_" + std::to_string(tiles) + ".mp4";
  std::int64_t frames = 0;
  std::string codec;
  for (auto _ : state) {
    std::ostringstream log;
    const render::WrittenVideo w = render::write_video(plan, path, log);
    frames += w.info.frames;
    codec = w.codec;
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.SetLabel(codec + " " + std::to_string(plan.frame_size().width) + "x" + std::to_string(plan.frame_size().height));
}
BENCHMARK(BM_WriteVideo)->ArgNames({"tiles", "workers"})->Args({1, 1})->Args({1, 2})->Args({4, 1})->Args({4, 2})
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
