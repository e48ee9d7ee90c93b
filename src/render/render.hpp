#pragma once
// `ipbench render`: a scenario's controllers side by side in one MP4, rendered off-screen by MuJoCo (OSMesa)
// from the recorded trajectories of the runs whose metrics it reports. docs/render.md.
#include <opencv2/core.hpp>

#include <ostream>
#include <string>
#include <vector>

#include "outputs/output_folder.hpp"
#include "engine/process_pool.hpp"

#include "render/frames.hpp"
#include "render/options.hpp"
#include "render/video_file.hpp"
#include "sim/scenario.hpp"

namespace ipbench::render {

struct RenderOptions {
  std::string scenario_path;
  sim::ScenarioOverrides overrides;   ///< --controller, --preset, --set
  std::vector<std::string> plugins;
  std::string out;                    ///< FILE.mp4; default <render.out_dir>/<scenario name>.mp4
  std::string gif;                    ///< optional preview FILE.gif
  VideoOverrides video;               ///< --fps, --size, --layout
  engine::Isolation isolation = engine::Isolation::process;  ///< where the controllers' runs happen
};

/// How a video was written.
struct WrittenVideo {
  VideoInfo info;                     ///< read back from the file
  std::string codec;
  std::vector<std::string> refused;   ///< codecs tried before the one used
  int workers = 1;
  double seconds = 0.0;
  std::string gl_renderer, gl_version;
};

/// Paints every frame of the plan with a pool of workers (one FramePainter, one OSMesa context each) and
/// encodes them in order into out's temporary file; the caller commits `out`. Every `preview_every`-th frame is
/// also appended to `preview` when it is not null. Progress goes to `log` (a bar on a terminal, plain lines
/// otherwise).
WrittenVideo write_video(const VideoPlan& plan, outputs::OutputFile& out, std::ostream& log,
                         std::vector<cv::Mat>* preview = nullptr, int preview_every = 1);
/// The same into `path`, committed (temporary name beside it, then rename).
WrittenVideo write_video(const VideoPlan& plan, const std::string& path, std::ostream& log,
                         std::vector<cv::Mat>* preview = nullptr, int preview_every = 1);

}  // namespace ipbench::render
