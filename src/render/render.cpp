#include "render/render.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "app/catalog.hpp"
#include "engine/controller_runs.hpp"
#include "app/writers.hpp"
#include "engine/work_pool.hpp"

namespace ipbench::render {
namespace fs = std::filesystem;

namespace {

bool ends_with(std::string s, const std::string& suffix) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string flow_yaml(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

int default_jobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned n = std::thread::hardware_concurrency();
  return n ? static_cast<int>(n) : 2;
}

}  // namespace

WrittenVideo write_video(const VideoPlan& plan, const std::string& path, std::ostream& log,
                         std::vector<cv::Mat>* preview, int preview_every) {
  app::OutputFile out(path);
  WrittenVideo w = write_video(plan, out, log, preview, preview_every);
  out.commit();
  return w;
}

WrittenVideo write_video(const VideoPlan& plan, app::OutputFile& output, std::ostream& log,
                         std::vector<cv::Mat>* preview, int preview_every) {
  const auto start = std::chrono::steady_clock::now();
  const int n = plan.frame_count();
  const int workers = std::clamp(default_jobs(plan.options().jobs), 1, std::max(n, 1));
  VideoFile file(output.final_path(), output.temp_path(), plan.options().fps, plan.frame_size(),
                 plan.options().codecs, log);
  WrittenVideo out;
  out.codec = file.codec();
  out.refused = file.refused();
  out.workers = workers;

  // Frame k is painted into slot k % R by whichever worker claimed it, and encoded in order by this thread;
  // a worker waits for its slot while the frame R before it is not yet encoded.
  const int R = 2 * workers + 1;
  std::vector<cv::Mat> slots;
  for (int i = 0; i < R; ++i) slots.emplace_back(plan.frame_size(), CV_8UC3);
  std::vector<int> slot_frame(R, -1);
  std::mutex mu;
  std::condition_variable ready, freed;
  int encoded = 0;
  bool stop = false;
  std::string error;
  std::atomic<int> next{0};
  auto worker = [&](int id) {
    try {
      FramePainter painter(plan);  // its OSMesa context is current on this thread only
      if (id == 0) {
        std::lock_guard<std::mutex> l(mu);
        out.gl_renderer = painter.renderer().gl_renderer();
        out.gl_version = painter.renderer().gl_version();
      }
      for (;;) {
        const int k = next.fetch_add(1);
        if (k >= n) return;
        {
          std::unique_lock<std::mutex> l(mu);
          freed.wait(l, [&] { return stop || k < encoded + R; });
          if (stop) return;
        }
        painter.paint(k, slots[k % R]);
        {
          std::lock_guard<std::mutex> l(mu);
          slot_frame[k % R] = k;
        }
        ready.notify_all();
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> l(mu);
      if (error.empty()) error = e.what();
      stop = true;
      ready.notify_all();
      freed.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < workers; ++j) pool.emplace_back(worker, j);
  auto halt = [&] {
    {
      std::lock_guard<std::mutex> l(mu);
      stop = true;
    }
    freed.notify_all();
    for (auto& t : pool) t.join();
  };

  const bool tty = ::isatty(STDERR_FILENO);
  int last_reported = 0;
  try {
    for (int k = 0; k < n; ++k) {
      {
        std::unique_lock<std::mutex> l(mu);
        ready.wait(l, [&] { return stop || slot_frame[k % R] == k; });
        if (stop) break;
      }
      const cv::Mat& frame = slots[k % R];
      file.write(frame);
      if (preview && k % preview_every == 0) {
        const int pw = plan.options().preview_width_px;
        cv::Mat small;
        if (frame.cols > pw) {
          const int ph = std::max(2, static_cast<int>(std::lround(static_cast<double>(frame.rows) * pw / frame.cols)));
          cv::resize(frame, small, {pw, ph}, 0, 0, cv::INTER_AREA);
        } else {
          small = frame.clone();
        }
        preview->push_back(small);
      }
      {
        std::lock_guard<std::mutex> l(mu);
        slot_frame[k % R] = -1;
        encoded = k + 1;
      }
      freed.notify_all();
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (tty) {
        const int width = 40, filled = width * (k + 1) / n;
        log << fmt::format("\r[{}{}] {}/{} frames, {:.0f} s", std::string(filled, '#'), std::string(width - filled, ' '),
                           k + 1, n, secs)
            << std::flush;
      } else if ((k + 1) * 10 / n > last_reported * 10 / n) {
        log << fmt::format("progress: {}/{} frames, {:.0f} s\n", k + 1, n, secs) << std::flush;
        last_reported = k + 1;
      }
    }
  } catch (...) {
    halt();
    throw;
  }
  halt();
  if (tty) log << "\n";
  if (!error.empty()) throw RenderError(error);
  out.info = file.finish();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

int command_render(const RenderOptions& o, std::ostream& log) {
  sim::Scenario loaded = sim::load_scenario(o.scenario_path, o.overrides);
  const VideoOptions v = video_options(loaded, o.video);
  if (!o.out.empty() && !ends_with(o.out, ".mp4"))
    throw ConfigError("--out " + o.out + ": expected a file name ending in .mp4");
  if (!o.gif.empty() && !ends_with(o.gif, ".gif"))
    throw ConfigError("--gif " + o.gif + ": expected a file name ending in .gif");
  const std::string path = o.out.empty() ? (fs::path(v.out_dir) / (loaded.name + ".mp4")).string() : o.out;
  const engine::Experiment ex =
      app::prepare_experiment(std::move(loaded), o.plugins, engine::ConfigureWhen::later);
  // Every output is checked and locked before the runs and the frames (an unwritable folder fails now), written
  // to a temporary name beside it and renamed into place.
  const std::string side_path = (fs::path(path).replace_extension(".json")).string();
  app::OutputFile video_out(path), side_out(side_path);
  std::optional<app::OutputFile> gif_out;
  if (!o.gif.empty()) gif_out.emplace(o.gif);
  const sim::Scenario& s = ex.scenario();
  const plant::CartPoleModel& model = ex.model();

  // One run per controller (in worker processes: controller code never runs in this one, which renders): the
  // frames and the metrics below both come from these traces.
  const std::vector<engine::ControllerOutcome> outcomes =
      engine::run_controllers(ex, {.jobs = v.jobs}, engine::isolation_for(s, o.isolation));
  bool any_failed = false;
  nlohmann::json metrics = nlohmann::json::object();
  for (const engine::ControllerOutcome& c : outcomes) {
    metrics[c.entry.name] = app::controller_metrics_json(c.run, c.entry.type);
    any_failed = any_failed || c.run.failure != sim::FailureReason::none;
    log << app::run_summary_line(c.entry.name, c.run) << "\n";
  }
  std::vector<Track> tracks;
  for (const engine::ControllerOutcome& c : outcomes) tracks.push_back({c.entry.name, &c.run});
  const VideoPlan plan(s, model, v, tracks);
  const cv::Size size = plan.frame_size();
  log << fmt::format("render: {} frames of {}x{} ({}x{} tiles of {}x{}{}), {} fps, camera {} at {:.2f} m\n",
                     plan.frame_count(), size.width, size.height, plan.columns(), plan.rows(), v.tile_width,
                     v.tile_height, v.chart_height_px > 0 ? fmt::format(" + {} px chart", v.chart_height_px) : "",
                     v.fps, v.follow ? "following each cart" : "fixed on the rail", plan.scene().camera.distance_m);
  log << "render settings: " << flow_yaml(v.resolved) << "\n";

  const int every = std::max(1, static_cast<int>(std::lround(static_cast<double>(v.fps) / v.preview_fps)));
  std::vector<cv::Mat> preview;
  const WrittenVideo w = write_video(plan, video_out, log, o.gif.empty() ? nullptr : &preview, every);
  video_out.commit();
  const auto bytes = fs::file_size(path);
  log << fmt::format("wrote {}: {} frames, {}x{}, {} ({}), {:.2f} MB, {:.1f} s ({:.1f} frames/s, {} workers, {})\n",
                     path, w.info.frames, w.info.width, w.info.height, w.info.fourcc, codec_name(w.info.fourcc),
                     bytes / 1e6, w.seconds, w.info.frames / std::max(w.seconds, 1e-9), w.workers, w.gl_renderer);

  nlohmann::json side = {{"video", fs::path(path).filename().string()},
                         {"frames", w.info.frames},
                         {"fps", v.fps},
                         {"size", {w.info.width, w.info.height}},
                         {"tile_size", {v.tile_width, v.tile_height}},
                         {"layout", {{"columns", plan.columns()}, {"rows", plan.rows()}}},
                         {"codec", w.info.fourcc},
                         {"codecs_refused", w.refused},
                         {"camera_distance_m", plan.scene().camera.distance_m},
                         {"gl_renderer", w.gl_renderer},
                         {"gl_version", w.gl_version},
                         {"opencv_version", CV_VERSION},
                         {"render", app::yaml_json(v.resolved)},
                         {"scenario", s.name},
                         {"scenario_file", s.file},
                         {"preset", s.preset},
                         {"tuned_from", s.tuned_from.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.tuned_from)},
                         {"disturbance", s.disturbances.describe()},
                         {"controllers", metrics},
                         {"provenance", app::provenance_json()}};
  std::vector<std::string> words{"ipbench", "render", o.scenario_path};
  const auto overrides = app::override_words(o.overrides, o.plugins);
  words.insert(words.end(), overrides.begin(), overrides.end());
  if (o.video.fps) words.insert(words.end(), {"--fps", std::to_string(*o.video.fps)});
  if (o.video.size) words.insert(words.end(), {"--size", *o.video.size});
  if (o.video.layout) words.insert(words.end(), {"--layout", *o.video.layout});
  side["provenance"]["command"] = app::shell_line(words);
  side_out.write(side.dump(2) + "\n");
  side_out.commit();
  log << "wrote " << side_path << "\n";
  if (gif_out) {
    const int delay_cs = std::max(2, static_cast<int>(std::lround(100.0 * every / v.fps)));
    gif_out->write(encode_gif(preview, delay_cs, o.gif));
    gif_out->commit();
    log << fmt::format("wrote {}: {} frames, {:.2f} MB\n", o.gif, preview.size(), fs::file_size(o.gif) / 1e6);
  }
  return any_failed ? 1 : 0;
}

}  // namespace ipbench::render
