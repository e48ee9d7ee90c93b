#pragma once
// What a video shows: the layout of the tiles (one per controller) and the strip chart, the state of each
// controller's cart-pole at each frame time taken from its recorded run, and the painting of one frame.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "render/options.hpp"
#include "render/tile_renderer.hpp"
#include "sim/simulation.hpp"

namespace ipbench::render {

/// One controller's recorded run (the RunResult of the run whose metrics are reported; it must outlive the plan).
struct Track {
  std::string name;
  const sim::RunResult* run = nullptr;
};

/// The disturbance shown in a tile at a frame: an arrow on the cart while a force acts or just after an impulse.
struct ArrowState {
  bool active = false;
  bool impulse = false;
  double value = 0.0;  ///< force [N] or impulse [N s]
};

/// Everything that is the same for every frame; shared read-only by the painters of all worker threads.
class VideoPlan {
 public:
  VideoPlan(const sim::Scenario& scenario, const plant::CartPoleModel& model, const VideoOptions& options,
            std::vector<Track> tracks);

  int frame_count() const { return frames_; }
  double frame_time(int k) const { return static_cast<double>(k) / options_.fps; }
  cv::Size frame_size() const { return frame_size_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  cv::Rect tile_rect(std::size_t i) const;
  cv::Rect chart_rect() const { return chart_rect_; }
  std::size_t track_count() const { return tracks_.size(); }
  const Track& track(std::size_t i) const { return tracks_[i]; }
  const SceneSetup& scene() const { return scene_; }
  const VideoOptions& options() const { return options_; }
  const plant::CartPoleModel& model() const { return model_; }

  /// The recorded physics step shown at time t: the nearest one, clamped to the run (a failed run ends early).
  std::size_t row(std::size_t i, double t) const;
  /// A column of the trace at a row: "t", "x", "x_dot", "theta", "theta_dot", "u", "F".
  double value(std::size_t i, std::size_t row, const std::string& column) const;
  TileState state(std::size_t i, double t) const;
  bool failed_at(std::size_t i, double t) const;
  ArrowState arrow(std::size_t i, double t) const;
  /// Largest |force| of any force disturbance over the runs (arrow scale); 0 when there is none.
  double max_force_N() const { return max_force_N_; }
  /// Chart colour of track i (BGR); never orange, the pole's colour.
  cv::Scalar colour(std::size_t i) const;
  /// The chart with axes, legend and every theta(t) curve, without the cursor.
  const cv::Mat& chart_background() const { return chart_; }
  /// Pixel column of time t and pixel row of theta in the chart image.
  double chart_x(double t) const;
  double chart_y(double theta) const;

 private:
  void draw_chart();
  int column_index(std::size_t i, const std::string& name) const;

  const sim::Scenario& scenario_;
  const plant::CartPoleModel& model_;
  VideoOptions options_;
  std::vector<Track> tracks_;
  SceneSetup scene_;
  int frames_ = 0, columns_ = 1, rows_ = 1;
  cv::Size frame_size_;
  cv::Rect chart_rect_;
  cv::Rect plot_;  // plot area inside the chart
  double theta_limit_ = 0.01, max_force_N_ = 0.0;
  cv::Mat chart_;
};

/// Paints frames of a plan. Owns a TileRenderer (an OSMesa context): make one per thread, on that thread.
class FramePainter {
 public:
  explicit FramePainter(const VideoPlan& plan);
  /// Frame k: every tile rendered from its run's state at frame_time(k), overlays, the chart with its cursor.
  void paint(int k, cv::Mat& frame);
  TileRenderer& renderer() { return renderer_; }

 private:
  void overlay(std::size_t i, double t, cv::Mat& tile);
  const VideoPlan& plan_;
  TileRenderer renderer_;
};

}  // namespace ipbench::render
