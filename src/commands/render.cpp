// `ipbench render`: every controller of a scenario run once (in workers), then the side-by-side video of those runs
// (src/render) and its JSON beside it.
#include "commands/render.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "engine/controller_runs.hpp"
#include "host/catalog.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/writers.hpp"

namespace ipbench::commands {
namespace fs = std::filesystem;
using namespace ipbench::render;  // this file is the render command over that library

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

}  // namespace

int command_render(const RenderOptions& o, std::ostream& log) {
  sim::Scenario loaded = sim::load_scenario(o.scenario_path, o.overrides);
  const VideoOptions v = video_options(loaded, o.video);
  if (!o.out.empty() && !ends_with(o.out, ".mp4"))
    throw ConfigError("--out " + o.out + ": expected a file name ending in .mp4");
  if (!o.gif.empty() && !ends_with(o.gif, ".gif"))
    throw ConfigError("--gif " + o.gif + ": expected a file name ending in .gif");
  const std::string path = o.out.empty() ? (fs::path(v.out_dir) / (loaded.name + ".mp4")).string() : o.out;
  const engine::Experiment ex =
      host::prepare_experiment(std::move(loaded), o.plugins, engine::ConfigureWhen::later);
  // Every output is checked and locked before the runs and the frames (an unwritable folder fails now), written
  // to a temporary name beside it and renamed into place.
  const std::string side_path = (fs::path(path).replace_extension(".json")).string();
  outputs::OutputFile video_out(path), side_out(side_path);
  std::optional<outputs::OutputFile> gif_out;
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
    metrics[c.entry.name] = outputs::controller_metrics_json(c.run, c.entry.type);
    any_failed = any_failed || c.run.failure != sim::FailureReason::none;
    log << outputs::run_summary_line(c.entry.name, c.run, s.input_unit) << "\n";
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
                         {"render", outputs::yaml_json(v.resolved)},
                         {"scenario", s.name},
                         {"scenario_file", s.file},
                         {"preset", s.preset},
                         {"tuned_from", s.tuned_from.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.tuned_from)},
                         {"disturbance", s.disturbances.describe()},
                         {"controllers", metrics},
                         {"provenance", outputs::provenance_json()}};
  std::vector<std::string> words{"ipbench", "render", o.scenario_path};
  const auto overrides = outputs::override_words(o.overrides, o.plugins);
  words.insert(words.end(), overrides.begin(), overrides.end());
  if (o.video.fps) words.insert(words.end(), {"--fps", std::to_string(*o.video.fps)});
  if (o.video.size) words.insert(words.end(), {"--size", *o.video.size});
  if (o.video.layout) words.insert(words.end(), {"--layout", *o.video.layout});
  side["provenance"]["command"] = outputs::shell_line(words);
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

}  // namespace ipbench::commands
