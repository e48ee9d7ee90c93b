#include "render/options.hpp"

#include <fmt/format.h>

#include <regex>

#include "render_default_yaml.hpp"

namespace ipbench::render {

const char* default_video_yaml() { return render_default_yaml; }

std::pair<int, int> parse_size(const std::string& text, const std::string& where) {
  static const std::regex re(R"(\s*(\d{1,5})\s*[xX]\s*(\d{1,5})\s*)");
  std::smatch m;
  const std::string expected = "expected WxH with even W and H in [16, 4096], e.g. 640x480, got '" + text + "'";
  if (!std::regex_match(text, m, re)) throw ConfigError(where + ": " + expected);
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 16 || h < 16 || w > 4096 || h > 4096 || w % 2 || h % 2) throw ConfigError(where + ": " + expected);
  return {w, h};
}

VideoOptions video_options(const sim::Scenario& s, const VideoOverrides& cli) {
  static const char* kDefaultsFile = "src/render/default.yaml";
  auto defaults_source = std::make_shared<ConfigSource>();
  defaults_source->file = kDefaultsFile;
  const YAML::Node defaults = load_yaml_string(render_default_yaml, kDefaultsFile);
  const YAML::Node& user = s.render;
  if (user.IsDefined() && !user.IsNull() && !user.IsMap())
    throw ConfigError(s.file + ":" + std::to_string(user.Mark().line + 1) +
                      ": render: expected a mapping of video settings (docs/render.md)");
  ConfigBlock b(s.render, s.source, "render", defaults, defaults_source);
  VideoOptions o;
  o.fps = b.get_int("fps", 30, Range::closed(1, 240));
  const std::string size = b.get_string("size");
  std::tie(o.tile_width, o.tile_height) = parse_size(size, b.where("size"));
  o.layout = b.get_string("layout", std::vector<std::string>{"grid", "row"});
  o.codecs = b.get_string_list("codecs", {});
  if (o.codecs.empty()) b.fail("codecs", "a non-empty list of FourCC codes such as [avc1, mp4v]");
  for (const auto& c : o.codecs)
    if (c.size() != 4) b.fail("codecs", "FourCC codes of exactly 4 characters such as avc1");
  o.out_dir = b.get_string("out_dir");
  o.jobs = b.get_int("jobs", 0, Range::closed(0, 64));
  ConfigBlock cam = b.child("camera");
  o.follow = cam.get_bool("follow", false);
  o.distance_m = cam.get_double("distance_m", Range::closed(0.0, 100.0));
  o.height_m = cam.get_double("height_m", Range::closed(-10.0, 10.0));
  o.margin_m = cam.get_double("margin_m", Range::closed(0.0, 10.0));
  cam.finish();
  ConfigBlock scene = b.child("scene");
  o.shadows = scene.get_bool("shadows", false);
  o.reflection = scene.get_bool("reflection", false);
  o.multisample = scene.get_int("multisample", 0, Range::closed(0, 16));
  scene.finish();
  ConfigBlock ov = b.child("overlay");
  o.impulse_arrow_s = ov.get_double("impulse_arrow_s", Range::closed(0.0, 10.0));
  o.chart_height_px = ov.get_int("chart_height_px", 160, Range::closed(0, 2048));
  if (o.chart_height_px % 2) ov.fail("chart_height_px", "an even number of pixels (H.264 4:2:0)");
  ov.finish();
  ConfigBlock pv = b.child("preview");
  o.preview_fps = pv.get_int("fps", 10, Range::closed(1, 50));
  o.preview_width_px = pv.get_int("width_px", 480, Range::closed(16, 4096));
  pv.finish();
  b.finish();
  YAML::Node resolved = b.resolved();

  if (cli.fps) {
    if (*cli.fps < 1 || *cli.fps > 240) throw ConfigError(fmt::format("--fps {}: expected 1 to 240", *cli.fps));
    o.fps = *cli.fps;
    resolved["fps"] = o.fps;
  }
  if (cli.size) {
    std::tie(o.tile_width, o.tile_height) = parse_size(*cli.size, "--size");
    resolved["size"] = fmt::format("{}x{}", o.tile_width, o.tile_height);
  }
  if (cli.layout) {
    if (*cli.layout != "grid" && *cli.layout != "row")
      throw ConfigError("--layout " + *cli.layout + ": expected grid or row");
    o.layout = *cli.layout;
    resolved["layout"] = o.layout;
  }
  o.resolved = resolved;
  return o;
}

}  // namespace ipbench::render
