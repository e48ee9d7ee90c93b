#include "plot/plot.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <stdexcept>
#include <cmath>

namespace ipbench::plot {
namespace {

const char* kColors[] = {"b", "r", "G", "m", "c", "k", "q", "e", "h", "n", "p", "u"};

}  // namespace

const char* plot_color(std::size_t i) { return kColors[i % (sizeof kColors / sizeof kColors[0])]; }

namespace {

// MathGL treats '\' and some characters in labels as TeX; keep names plain.
std::string plain(const std::string& s) {
  std::string out;
  for (char ch : s) out += (ch == '_') ? ' ' : ch;
  return out;
}

}  // namespace

void panel(mglGraph& gr, const std::vector<Series>& series, const std::string& title, const std::string& xlabel,
           const std::string& ylabel, bool legend, bool logx, const char* style_suffix, double title_size, bool logy) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(s.x[i])) continue;
      if ((logx && !(s.x[i] > 0)) || (logy && !(s.y[i] > 0))) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = -1, y1 = 1;
  const bool scatter = std::string(style_suffix).find(' ') != std::string::npos;
  if (scatter) {  // pole maps: room around the markers and a symmetric imaginary axis
    const double ymax = std::max({std::abs(y0), std::abs(y1), 1.0});
    y0 = -ymax;
    y1 = ymax;
    const double xpad = 0.1 * std::max(x1 - x0, 1.0);
    x0 -= xpad;
    x1 += xpad;
  }
  if (logy) {
    if (y1 / y0 < 1.0 + 1e-9) y0 /= 2, y1 *= 2;
    gr.SetRanges(x0, x1, y0 / 1.2, y1 * 1.2);
  } else {
    if (y1 - y0 < 1e-12) y0 -= 1e-3, y1 += 1e-3;
    const double pad = 0.05 * (y1 - y0);
    gr.SetRanges(x0, x1, y0 - pad, y1 + pad);
  }
  gr.SetFunc(logx ? "lg(x)" : "", logy ? "lg(y)" : "");
  // The quantity and unit go in the title: MathGL's rotated y label collides with exponent tick labels.
  // Printed in axes-relative coordinates ('a'), just above the box: MathGL's Title() puts the
  // text where large fonts are cut off by the picture's edge. Negative sizes are relative to the default.
  gr.Puts(mglPoint(0.5, 1.08), (title + ": " + ylabel).c_str(), ":aC", title_size);
  gr.Axis();
  gr.Grid("xy", "h:");
  gr.Label('x', xlabel.c_str(), 0);
  gr.ClearLegend();
  for (size_t i = 0; i < series.size(); ++i) {
    if (series[i].x.empty()) {  // a run whose worker failed: no trace, only its name in the legend
      if (legend && !series[i].label.empty())
        gr.AddLegend((plain(series[i].label) + " (no trace)").c_str(), (std::string(plot_color(i)) + style_suffix).c_str());
      continue;
    }
    mglData x(static_cast<long>(series[i].x.size())), y(static_cast<long>(series[i].y.size()));
    for (size_t k = 0; k < series[i].x.size(); ++k) {
      x.a[k] = series[i].x[k];
      y.a[k] = series[i].y[k];
    }
    const std::string style = series[i].style.empty() ? std::string(plot_color(i)) + style_suffix : series[i].style;
    gr.Plot(x, y, style.c_str());
    if (legend && !series[i].label.empty()) gr.AddLegend(plain(series[i].label).c_str(), style.c_str());
  }
  if (legend) gr.Legend(1, 1, "#", "size 3");
}

std::string png_from_rgb(const unsigned char* rgb, int width_px, int height_px) {
  // OpenCV wants BGR; a copy, so MathGL's buffer is left alone.
  const cv::Mat image(height_px, width_px, CV_8UC3, const_cast<unsigned char*>(rgb));
  cv::Mat bgr(image.size(), CV_8UC3);
  cv::mixChannels(std::vector<cv::Mat>{image}, std::vector<cv::Mat>{bgr}, {0, 2, 1, 1, 2, 0});
  std::vector<unsigned char> png;
  // Level 9: the figures are committed under results/; OpenCV's PNG encoder writes no time stamp.
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    throw std::runtime_error("PNG encoding of a figure failed");
  return std::string(png.begin(), png.end());
}

}  // namespace ipbench::plot
