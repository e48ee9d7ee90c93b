// The figures are drawn by MathGL in memory and encoded by our code (MathGL's own PNG writer aborts the process
// through libpng on a full disk): the same pixels as MathGL's writer, the same bytes on every run.
#include <gtest/gtest.h>
#include <mgl2/mgl.h>

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "table4/figures.hpp"
#include "plot/plot.hpp"

namespace fs = std::filesystem;

namespace {

std::unique_ptr<mglGraph> draw() {
  auto gr = std::make_unique<mglGraph>(0, 320, 200);
  mglData y(64);
  y.Modify("sin(6*pi*x)");
  gr->SetRanges(0, 1, -1, 1);
  gr->Puts(mglPoint(0.5, 1.08), "Fig. x: theta [rad]", ":aC", -1.6);
  gr->Axis();
  gr->Grid("xy", "h:");
  gr->Plot(y, "r");
  return gr;
}

}  // namespace

TEST(Figures, PngFromMathGlsPixelsHasItsWritersPixelsAndTheSameBytesEveryTime) {
  auto a = draw(), b = draw();
  const std::string png = ipbench::plot::png_from_rgb(a->GetRGB(), a->GetWidth(), a->GetHeight());
  EXPECT_EQ(png, ipbench::plot::png_from_rgb(b->GetRGB(), b->GetWidth(), b->GetHeight()));
  ASSERT_EQ(png.substr(1, 3), "PNG");
  const fs::path dir = fs::path(IPBENCH_TEST_TMP) / "figures_png";
  fs::create_directories(dir);
  const fs::path reference = dir / "mathgl.png";
  a->WritePNG(reference.c_str(), "", false);  // what the figures were written with before
  const cv::Mat theirs = cv::imread(reference.string(), cv::IMREAD_COLOR);
  const cv::Mat ours = cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(theirs.empty());
  ASSERT_EQ(ours.size(), theirs.size());
  EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0);
}
