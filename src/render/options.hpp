#pragma once
// Settings of `ipbench render`: defaults in src/render/default.yaml, overridden by a scenario's `render:` block,
// --set render.KEY=VALUE, and the --fps/--size/--layout flags, in that order. Output layer only.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace ipbench::render {

struct VideoOptions {
  int fps = 30;
  int tile_width = 640, tile_height = 480;
  std::string layout = "grid";            ///< "grid" or "row"
  std::vector<std::string> codecs{"avc1", "mp4v"};
  std::string out_dir = "results/videos";
  int jobs = 0;                           ///< 0: all cores
  bool follow = false;
  double distance_m = 0.0;                ///< 0: fit
  double height_m = 0.25;
  double margin_m = 0.15;
  bool shadows = false, reflection = false;
  int multisample = 0;
  double impulse_arrow_s = 0.2;
  int chart_height_px = 160;
  int preview_fps = 10, preview_width_px = 480;
  YAML::Node resolved;                    ///< every value above, as the sidecar echoes it
};

/// Command-line flags; each replaces the scenario's value (and is checked with the flag's name in messages).
struct VideoOverrides {
  std::optional<int> fps;
  std::optional<std::string> size;    ///< "WxH"
  std::optional<std::string> layout;
};

/// The built-in defaults (src/render/default.yaml) as text.
const char* default_video_yaml();

/// Parses "WxH" (both even, 16..4096); throws ConfigError "WHERE: expected ..." otherwise.
std::pair<int, int> parse_size(const std::string& text, const std::string& where);

/// The video settings of a scenario: defaults, its `render:` block, then the flags. ConfigError on bad input.
VideoOptions video_options(const sim::Scenario& scenario, const VideoOverrides& overrides = {});

}  // namespace ipbench::render
