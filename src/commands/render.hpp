#pragma once
// `ipbench render` (docs/render.md).
#include <ostream>

#include "render/render.hpp"

namespace ipbench::commands {

/// Runs every controller of the scenario once, then writes FILE.mp4 from those runs' traces and FILE.json
/// beside it (their metrics, the video settings used, provenance). Exit code as `ipbench run`: 0, or 1 when a
/// run failed (the video is still written, the failed tile says FAILED).
int command_render(const render::RenderOptions& options, std::ostream& log);

}  // namespace ipbench::commands
