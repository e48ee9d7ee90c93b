#pragma once
// One MathGL panel of line (or marker) series with its title, axes and legend: what every figure of ipbench draws
// (the paper's figures, tuning convergence, fronts).
#include <mgl2/mgl.h>

#include <cstddef>
#include <string>
#include <vector>

namespace ipbench::plot {

/// One curve: points (x, y), its legend label and, optionally, its own MathGL style (else the panel's colour i).
struct Series {
  std::vector<double> x, y;
  std::string label;
  std::string style;  ///< e.g. "b o" for blue markers only; empty: colour by position + the panel's style suffix
};

/// MathGL colour code of the i-th series.
const char* plot_color(std::size_t i);

/// Draws the series into the current subplot of gr. A style_suffix with a space draws markers without lines
/// (pole maps; their ranges get a margin and a symmetric y axis). logx/logy: logarithmic axes (positive data only).
void panel(mglGraph& gr, const std::vector<Series>& series, const std::string& title, const std::string& xlabel,
           const std::string& ylabel, bool legend, bool logx = false, const char* style_suffix = "",
           double title_size = -1.6, bool logy = false);

/// An 8-bit RGB image (rows top to bottom, 3 bytes a pixel) as PNG bytes; deterministic.
std::string png_from_rgb(const unsigned char* rgb, int width_px, int height_px);

}  // namespace ipbench::plot
