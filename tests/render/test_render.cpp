// ipbench render: headless MP4s that decode with the expected frames and size, pole angles read back from the
// pixels that match the trace, codec fallback, errors, and the settings' defaults.
#include <gif_lib.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "render/render.hpp"
#include "run_binary.hpp"
#include "host/catalog.hpp"

namespace fs = std::filesystem;
using namespace ipbench;

namespace {

using Result = ipbench::test::CommandResult;
using ipbench::test::read_json;
using ipbench::test::write_file;

// The real binary, without a display: nothing may need X11.
Result run(const std::string& args) {
  return ipbench::test::run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(IPBENCH_BIN) + " " + args);
}

std::string data(const std::string& name) { return std::string(IPBENCH_SOURCE_DIR) + "/tests/render/data/" + name; }

fs::path tmp_dir(const std::string& name) {
  fs::path d = fs::path(IPBENCH_TEST_TMP) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}


// Decodes every frame (not just the container's count).
std::vector<cv::Mat> decode_all(const fs::path& p) {
  cv::VideoCapture cap(p.string(), cv::CAP_FFMPEG);
  std::vector<cv::Mat> frames;
  cv::Mat f;
  while (cap.isOpened() && cap.read(f)) frames.push_back(f.clone());
  return frames;
}

// The pole's angle in a tile, from its pixels: segment the orange pole (hue 8..28 of 180, saturated, bright),
// take the middle of the orange run in each image row (on the pole's axis, since the pole is a band of constant
// width), drop the rows at both ends (the cart hides the pole's foot behind a horizontal edge; the tip is
// round), and fit x = a y + b by least squares. The camera looks level along +y, so the cart-pole's plane is
// parallel to the image plane and the angle on screen is the true angle: theta = atan(a) (theta > 0 tips the
// top toward -x, i.e. left, as y decreases upward). Returns NaN when fewer than 20 rows are found.
double pole_angle_from_pixels(const cv::Mat& tile_bgr, int* rows_used = nullptr) {
  cv::Mat hsv, mask;
  cv::cvtColor(tile_bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(8, 120, 120), cv::Scalar(28, 255, 255), mask);
  std::vector<double> ys, xs;
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* row = mask.ptr<uchar>(y);
    int lo = -1, hi = -1, count = 0;
    for (int x = 0; x < mask.cols; ++x)
      if (row[x]) {
        if (lo < 0) lo = x;
        hi = x;
        ++count;
      }
    if (count >= 2) {
      ys.push_back(y);
      xs.push_back(0.5 * (lo + hi));
    }
  }
  const std::size_t trim = 4;
  if (ys.size() < 20 + 2 * trim) return std::nan("");
  double sy = 0, sx = 0, syy = 0, sxy = 0;
  const std::size_t n = ys.size() - 2 * trim;
  for (std::size_t i = trim; i < ys.size() - trim; ++i) {
    sy += ys[i];
    sx += xs[i];
    syy += ys[i] * ys[i];
    sxy += xs[i] * ys[i];
  }
  const double a = (n * sxy - sx * sy) / (n * syy - sy * sy);
  if (rows_used) *rows_used = static_cast<int>(n);
  return std::atan(a);
}

// A scenario from tests/render/data run once with its first controller, as `ipbench render` would run it.
struct FirstRun {
  std::shared_ptr<engine::Experiment> experiment;
  const sim::Scenario& scenario;
  const plant::CartPoleModel* model;
  sim::RunResult run;
};

FirstRun run_first_controller(const std::string& name) {
  const auto ex = std::make_shared<engine::Experiment>(host::load_experiment(data(name), {}));
  return FirstRun{ex, ex->scenario(), &ex->model(), ex->run(0)};
}

}  // namespace

TEST(RenderOptions, DefaultsComeFromOneFileAndAreEchoed) {
  auto src = std::make_shared<ConfigSource>();
  src->file = "inline.yaml";
  const sim::Scenario s = sim::parse_scenario(load_yaml_string("name: x\ncontrollers: {lqr: {}}\n", "inline.yaml"), src, {});
  const render::VideoOptions v = render::video_options(s);
  EXPECT_EQ(v.fps, 30);
  EXPECT_EQ(v.tile_width, 640);
  EXPECT_EQ(v.tile_height, 480);
  EXPECT_EQ(v.layout, "grid");
  EXPECT_EQ(v.codecs, (std::vector<std::string>{"avc1", "mp4v"}));
  EXPECT_EQ(v.resolved["fps"].as<int>(), 30);
  EXPECT_EQ(v.resolved["camera"]["follow"].as<bool>(), false);
  EXPECT_EQ(v.resolved["overlay"]["chart_height_px"].as<int>(), 160);
  // The scenario's block, then the flags.
  const sim::Scenario s2 = sim::parse_scenario(
      load_yaml_string("name: x\ncontrollers: {lqr: {}}\nrender: {fps: 24, size: 320x240, camera: {follow: true}}\n",
                       "inline.yaml"),
      src, {});
  render::VideoOverrides cli;
  cli.size = "800x600";
  const render::VideoOptions v2 = render::video_options(s2, cli);
  EXPECT_EQ(v2.fps, 24);
  EXPECT_TRUE(v2.follow);
  EXPECT_EQ(v2.tile_width, 800);
  EXPECT_EQ(v2.resolved["size"].as<std::string>(), "800x600");
}

TEST(RenderOptions, BadValuesNameTheirPlace) {
  auto src = std::make_shared<ConfigSource>();
  src->file = "bad.yaml";
  auto parse = [&](const std::string& yaml) {
    return sim::parse_scenario(load_yaml_string(yaml, "bad.yaml"), src, {});
  };
  auto message = [&](const std::string& yaml, const render::VideoOverrides& o = {}) {
    try {
      render::video_options(parse(yaml), o);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("name: x\ncontrollers: {lqr: {}}\nrender:\n  fps: 0\n").find("bad.yaml:4: render.fps"),
            std::string::npos);
  EXPECT_NE(message("name: x\ncontrollers: {lqr: {}}\nrender: {size: 641x480}\n").find("render.size: expected WxH"),
            std::string::npos);
  EXPECT_NE(message("name: x\ncontrollers: {lqr: {}}\nrender: {colour: red}\n").find("render.colour"),
            std::string::npos);
  EXPECT_NE(message("name: x\ncontrollers: {lqr: {}}\nrender: {camera: {zoom: 2}}\n").find("render.camera.zoom"),
            std::string::npos);
  render::VideoOverrides o;
  o.size = "640x";
  EXPECT_NE(message("name: x\ncontrollers: {lqr: {}}\n", o).find("--size: expected WxH"), std::string::npos);
  EXPECT_EQ(render::parse_size("1280x720", "x"), (std::pair<int, int>{1280, 720}));
}

TEST(Render, HeadlessMp4DecodesWithDurationTimesFpsFramesAndTheLayoutSize) {
  const fs::path dir = tmp_dir("two");
  const fs::path out = dir / "two.mp4";
  const Result r = run("render " + data("two.yaml") + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto frames = decode_all(out);
  // 1 s x 30 fps; two 320x240 tiles in a row over a 120 px chart.
  ASSERT_EQ(frames.size(), 30u) << r.out;
  EXPECT_EQ(frames.front().cols, 640);
  EXPECT_EQ(frames.front().rows, 240 + 120);
  const render::VideoInfo info = render::probe_video(out.string());
  EXPECT_EQ(info.frames, 30);
  EXPECT_EQ(info.fourcc, "avc1") << "OpenCV 4.6 with FFmpeg writes H.264 here (notes section 6)";
  EXPECT_NEAR(info.fps, 30.0, 1e-6);
  const nlohmann::json side = read_json(dir / "two.json");
  EXPECT_EQ(side["frames"], 30);
  EXPECT_EQ(side["codec"], "avc1");
  EXPECT_EQ(side["render"]["fps"], 30);
  EXPECT_EQ(side["render"]["size"], "320x240");
  EXPECT_TRUE(side["controllers"].contains("lqr"));
  EXPECT_TRUE(side["controllers"].contains("lqr_soft"));
  // Not a terminal: plain progress lines; the settings are echoed; no temporary file is left behind.
  EXPECT_NE(r.out.find("progress: 30/30 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("render settings: {fps: 30, size: 320x240, layout: row"), std::string::npos) << r.out;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST(Render, FlagsOverrideTheScenarioAndTheDefaultOutputIsUnderResultsVideos) {
  const fs::path dir = tmp_dir("flags");
  // Run from a scratch folder so the default path results/videos/<name>.mp4 lands there.
  const Result r = run("render " + data("two.yaml") + " --fps 10 --size 160x120 --layout grid --controller lqr" +
                       " --set render.out_dir=" + (dir / "results/videos").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path out = dir / "results/videos/render_two.mp4";
  ASSERT_TRUE(fs::exists(out)) << r.out;
  const render::VideoInfo info = render::probe_video(out.string());
  EXPECT_EQ(info.frames, 10);  // 1 s x 10 fps
  EXPECT_EQ(info.width, 160);  // one controller, one tile
  EXPECT_EQ(info.height, 120 + 120);
}

TEST(Render, FramesAndMetricsComeFromTheSameRunsAsIpbenchRun) {
  const fs::path dir = tmp_dir("same_runs");
  const Result r = run("render " + data("two.yaml") + " --out " + (dir / "v.mp4").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const Result rr = run("run " + data("two.yaml") + " --out " + (dir / "run").string());
  ASSERT_EQ(rr.code, 0) << rr.out;
  const nlohmann::json side = read_json(dir / "v.json"), run_metrics = read_json(dir / "run" / "metrics.json");
  for (const char* c : {"lqr", "lqr_soft"})
    for (const char* key : {"max_abs_theta_rad", "max_abs_x_m", "settling_time_s", "control_energy"})
      EXPECT_EQ(side["controllers"][c][key], run_metrics["controllers"][c][key]) << c << " " << key;
}

// The pole's angle read back from the pixels of the frame at the disturbance's peak (and two others) matches
// the recorded theta of the step that frame shows.
//
// Tolerance 0.005 rad (0.29 deg). The fit's error comes from pixel quantisation of the row midpoints (+-0.5 px,
// about 0.3 px rms, over ~150 rows of a ~150 px pole: a slope error of order 0.3 px / (150 px x sqrt(150 / 12))
// ~ 6e-4 rad; the worst case, half a pixel the same way at both ends, is atan(1 / 150) = 7e-3 rad), and from
// H.264's lossy coding, which moves edges by a fraction of a pixel. The frame shows the recorded step nearest its
// time, so no interpolation error enters. Seen: 1e-4 rad on the painted frame, 1e-3 rad after H.264. A wrong
// sign, a wrong hinge mapping or a frame from another time would miss by up to the peak angle (0.25 rad). A frame
// one physics step (1 ms) off would move the pole by |theta_dot| x 1 ms (a few mrad here), which this test does
// not resolve: VideoPlan.FrameKShowsTheRecordedStepNearestKOverFps checks that mapping exactly.
TEST(Render, PoleAngleFromPixelsAtTheDisturbancePeakMatchesTheTrace) {
  const FirstRun first = run_first_controller("peak.yaml");
  const sim::Scenario& s = first.scenario;
  const plant::CartPoleModel& model = *first.model;
  const sim::RunResult& run = first.run;
  ASSERT_EQ(run.failure, sim::FailureReason::none);
  render::VideoOptions v = render::video_options(s);
  const render::VideoPlan plan(s, model, v, {{"lqr", &run}});

  // The physics step of the largest |theta| and the frame nearest it.
  std::size_t peak = 0;
  for (std::size_t k = 0; k < run.rows; ++k)
    if (std::abs(plan.value(0, k, "theta")) > std::abs(plan.value(0, peak, "theta"))) peak = k;
  const double t_peak = plan.value(0, peak, "t");
  const int k_peak = static_cast<int>(std::lround(t_peak * v.fps));
  ASSERT_GT(std::abs(plan.value(0, peak, "theta")), 0.1) << "the test needs a visible angle";

  const fs::path dir = tmp_dir("peak");
  std::ostringstream log;
  const render::WrittenVideo w = render::write_video(plan, (dir / "peak.mp4").string(), log);
  ASSERT_EQ(w.info.frames, plan.frame_count());
  const auto frames = decode_all(dir / "peak.mp4");
  ASSERT_EQ(static_cast<int>(frames.size()), plan.frame_count());

  render::FramePainter painter(plan);
  cv::Mat painted(plan.frame_size(), CV_8UC3);
  const double tolerance = 0.005;
  double worst = 0.0;
  for (int k : {k_peak, k_peak + 8, plan.frame_count() - 1}) {
    const double expected = plan.value(0, plan.row(0, plan.frame_time(k)), "theta");
    painter.paint(k, painted);
    int rows = 0;
    const double from_painted = pole_angle_from_pixels(painted(plan.tile_rect(0)), &rows);
    const double from_video = pole_angle_from_pixels(frames[k](plan.tile_rect(0)));
    ASSERT_GT(rows, 60) << "frame " << k;
    EXPECT_NEAR(from_painted, expected, tolerance) << "frame " << k << " (painted)";
    EXPECT_NEAR(from_video, expected, tolerance) << "frame " << k << " (decoded MP4)";
    worst = std::max({worst, std::abs(from_painted - expected), std::abs(from_video - expected)});
    std::printf("frame %d t = %.4f s: trace theta %+.5f rad, pixels %+.5f (painted) %+.5f (MP4), %d rows\n", k,
                plan.frame_time(k), expected, from_painted, from_video, rows);
  }
  std::printf("worst |pixel angle - trace theta| = %.5f rad (tolerance %.3f)\n", worst, tolerance);
  // A tile 642 px wide: its RGB rows (1926 bytes) are not 4-byte aligned; a wrong GL_PACK_ALIGNMENT would shear
  // the image and tilt the pole.
  {
    render::VideoOverrides odd;
    odd.size = "642x482";
    const render::VideoPlan odd_plan(s, model, render::video_options(s, odd), {{"lqr", &run}});
    render::FramePainter odd_painter(odd_plan);
    cv::Mat f(odd_plan.frame_size(), CV_8UC3);
    odd_painter.paint(k_peak, f);
    const double expected = odd_plan.value(0, odd_plan.row(0, odd_plan.frame_time(k_peak)), "theta");
    EXPECT_NEAR(pole_angle_from_pixels(f(odd_plan.tile_rect(0))), expected, tolerance) << "642x482 tile";
  }
  // The projection the overlays use (TileRenderer::project) agrees with the pixels: points along the pole's
  // axis land on orange pixels, a point 0.1 m beyond its tip does not.
  const render::TileState st = plan.state(0, plan.frame_time(k_peak));
  painter.paint(k_peak, painted);
  cv::Mat hsv, mask;
  cv::cvtColor(painted(plan.tile_rect(0)), hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(8, 120, 120), cv::Scalar(28, 255, 255), mask);
  auto on_pole = [&](double along_m) {
    const cv::Point2d p = painter.renderer().project(st.x_m - along_m * std::sin(st.theta_rad), 0.0,
                                                     along_m * std::cos(st.theta_rad));
    const int u = static_cast<int>(std::lround(p.x)), v = static_cast<int>(std::lround(p.y));
    return u >= 0 && v >= 0 && u < mask.cols && v < mask.rows && mask.at<uchar>(v, u) != 0;
  };
  for (double along : {0.1, 0.3, 0.5, 0.58}) EXPECT_TRUE(on_pole(along)) << along << " m along the pole";
  EXPECT_FALSE(on_pole(0.7));
}

TEST(VideoPlan, FrameKShowsTheRecordedStepNearestKOverFps) {
  const FirstRun first = run_first_controller("two.yaml");
  const sim::Scenario& s = first.scenario;
  const plant::CartPoleModel& model = *first.model;
  const sim::RunResult& run = first.run;
  render::VideoOverrides fps;
  fps.fps = 24;  // not a divisor of the 1000 Hz physics rate
  const render::VideoPlan plan(s, model, render::video_options(s, fps), {{"lqr", &run}});
  ASSERT_EQ(plan.frame_count(), 24);  // 1 s x 24 fps
  const std::size_t cols = run.columns.size();
  for (int k = 0; k < plan.frame_count(); ++k) {
    const std::size_t row = static_cast<std::size_t>(std::llround(k / 24.0 / 0.001));
    ASSERT_EQ(plan.row(0, plan.frame_time(k)), row) << k;
    const render::TileState st = plan.state(0, plan.frame_time(k));
    EXPECT_EQ(st.x_m, run.data[row * cols + 1]);
    EXPECT_EQ(st.theta_rad, run.data[row * cols + 3]);
    EXPECT_NEAR(run.data[row * cols + 0], plan.frame_time(k), 0.5e-3 + 1e-12);
  }
}

// The cart's horizontal pixel position (centroid of its saturated blue, below the text block) in a tile.
double cart_column(const cv::Mat& tile) {
  cv::Mat hsv, mask;
  cv::cvtColor(tile(cv::Rect(0, tile.rows / 3, tile.cols, tile.rows - tile.rows / 3)), hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, cv::Scalar(95, 150, 150), cv::Scalar(125, 255, 255), mask);
  const cv::Moments m = cv::moments(mask, true);
  return m.m00 > 0 ? m.m10 / m.m00 : std::nan("");
}

TEST(Render, TheFixedCameraShowsTheCartMoveAndTheFollowingCameraKeepsItCentred) {
  const FirstRun first = run_first_controller("fails.yaml");  // the cart runs to the rail end
  const sim::Scenario& s = first.scenario;
  const plant::CartPoleModel& model = *first.model;
  const sim::RunResult& run = first.run;
  render::VideoOptions fixed = render::video_options(s), follow = fixed;
  follow.follow = true;
  const render::VideoPlan fixed_plan(s, model, fixed, {{"w", &run}}), follow_plan(s, model, follow, {{"w", &run}});
  render::FramePainter fixed_painter(fixed_plan), follow_painter(follow_plan);
  cv::Mat f(fixed_plan.frame_size(), CV_8UC3);
  const int k_end = static_cast<int>(std::floor(run.failure_time_s * fixed.fps));  // cart near the rail end
  const double x_end = fixed_plan.state(0, fixed_plan.frame_time(k_end)).x_m;
  ASSERT_GT(std::abs(x_end), 0.5);
  const double centre = 0.5 * fixed.tile_width;
  fixed_painter.paint(0, f);
  EXPECT_NEAR(cart_column(f(fixed_plan.tile_rect(0))), centre, 2.0);  // x = 0: the rail is centred
  fixed_painter.paint(k_end, f);
  const double moved = cart_column(f(fixed_plan.tile_rect(0))) - centre;
  EXPECT_GT(std::abs(moved), 0.3 * centre);
  EXPECT_EQ(moved > 0, x_end > 0);  // +x is to the right
  follow_painter.paint(k_end, f);
  EXPECT_NEAR(cart_column(f(follow_plan.tile_rect(0))), centre, 2.0);
}

TEST(Render, FallsBackToTheNextCodecWithAClearMessage) {
  const fs::path dir = tmp_dir("fallback");
  const fs::path out = dir / "fb.mp4";
  const Result r = run("render " + data("two.yaml") + " --fps 10 --set 'render.codecs=[zzzz, mp4v]' --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("render: codec zzzz (zzzz) is not available to OpenCV's FFmpeg backend here; falling back to mp4v "
                       "(MPEG-4 Part 2)"),
            std::string::npos)
      << r.out;
  const render::VideoInfo info = render::probe_video(out.string());
  EXPECT_EQ(info.fourcc, "mp4v");
  EXPECT_EQ(info.frames, 10);
  const nlohmann::json side = read_json(dir / "fb.json");
  EXPECT_EQ(side["codec"], "mp4v");
  EXPECT_EQ(side["codecs_refused"], nlohmann::json::array({"zzzz"}));
}

TEST(Render, NoUsableCodecIsAnErrorAndLeavesNoFile) {
  const fs::path dir = tmp_dir("nocodec");
  const Result r = run("render " + data("two.yaml") + " --set 'render.codecs=[zzzz]' --out " + (dir / "x.mp4").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("opened none of the codecs zzzz"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Render, BadInputIsExitCodeTwoWithOneLine) {
  const fs::path dir = tmp_dir("bad");
  Result r = run("render " + data("two.yaml") + " --size 641x480 --out " + (dir / "x.mp4").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--size: expected WxH with even W and H"), std::string::npos) << r.out;
  r = run("render " + data("two.yaml") + " --layout diagonal");
  EXPECT_EQ(r.code, 2);
  r = run("render " + data("two.yaml") + " --out " + (dir / "x.avi").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("expected a file name ending in .mp4"), std::string::npos) << r.out;
  const std::string bad = write_file(dir / "bad.yaml", "name: b\ncontrollers: {lqr: {}}\nrender:\n  layout: diagonal\n");
  r = run("render " + bad + " --out " + (dir / "x.mp4").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.yaml:4: render.layout: expected"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "x.mp4"));
}

TEST(Render, AFailedRunIsRenderedWithFailedAndExitCodeOne) {
  const fs::path dir = tmp_dir("fails");
  const fs::path out = dir / "f.mp4";
  const Result r = run("render " + data("fails.yaml") + " --out " + out.string());
  ASSERT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("lqr_weak: FAILED at t = "), std::string::npos) << r.out;
  const nlohmann::json side = read_json(dir / "f.json");
  ASSERT_TRUE(side["controllers"]["lqr_weak"]["failed"].get<bool>());
  const double t_fail = side["controllers"]["lqr_weak"]["failure_time_s"].get<double>();
  const auto frames = decode_all(out);
  ASSERT_EQ(frames.size(), 45u);  // 1.5 s x 30 fps
  // Red text in the tile's middle band after the failure, none before it.
  auto red_pixels = [](const cv::Mat& f) {  // the middle of the tile, clear of the red rail stops at its sides
    cv::Mat band = f(cv::Rect(60, 80, 200, 100)), mask;
    cv::inRange(band, cv::Scalar(0, 0, 170), cv::Scalar(110, 110, 255), mask);
    return cv::countNonZero(mask);
  };
  EXPECT_LT(red_pixels(frames.front()), 20);
  const int after = static_cast<int>(std::ceil(t_fail * 30)) + 1;
  ASSERT_LT(after, 45);
  EXPECT_GT(red_pixels(frames[after]), 300);
}

TEST(Render, GifPreviewIsAnAnimatedGif) {
  const fs::path dir = tmp_dir("gif");
  const Result r = run("render " + data("two.yaml") + " --out " + (dir / "v.mp4").string() + " --gif " +
                       (dir / "v.gif").string());
  ASSERT_EQ(r.code, 0) << r.out;
  int error = 0;
  GifFileType* gif = DGifOpenFileName((dir / "v.gif").string().c_str(), &error);
  ASSERT_NE(gif, nullptr);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK);
  EXPECT_EQ(gif->ImageCount, 10);  // 30 frames, every 3rd (30 fps -> 10 fps preview)
  EXPECT_EQ(gif->SWidth, 480);     // preview.width_px (the video is 640 wide)
  DGifCloseFile(gif, &error);
}
