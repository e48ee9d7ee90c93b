#pragma once
// One controller's view of the cart-pole, rendered by MuJoCo off-screen through OSMesa (software, no display,
// no GPU). Each TileRenderer owns its OSMesa context, mjrContext, mjvScene and mjData, so threads render in
// parallel with one renderer each. Output layer only: control code never includes this.
#include <opencv2/core.hpp>

#include <memory>

#include "plant/cartpole_plant.hpp"

namespace ipbench::render {

/// Thrown when the off-screen context cannot be made (no OSMesa, context creation failed).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The camera of every tile: a free camera looking along +y, level (elevation 0), at `distance_m` from the
/// cart-pole's plane y = 0, so that plane is parallel to the image plane (angles on screen are true angles).
struct CameraSetup {
  double distance_m = 2.5;
  double lookat_x_m = 0.0;  ///< fixed camera: the x it looks at
  double lookat_z_m = 0.25;
  bool follow = false;      ///< true: look at the cart's x instead of lookat_x_m
};

/// What the renderer needs from the video settings.
struct SceneSetup {
  int width = 640, height = 480;
  bool shadows = false, reflection = false;
  int multisample = 0;
  CameraSetup camera;
};

/// One cart-pole state in the plant's convention (theta = hinge_sign * qpos[hinge]).
struct TileState {
  double x_m = 0, x_dot_mps = 0, theta_rad = 0, theta_dot_radps = 0;
};

class TileRenderer {
 public:
  /// Copies the model (so its visual settings can be adjusted), creates an OSMesa context on this thread and
  /// MuJoCo's rendering context. Throws RenderError.
  TileRenderer(const plant::CartPoleModel& model, const SceneSetup& setup);
  ~TileRenderer();
  TileRenderer(const TileRenderer&) = delete;
  TileRenderer& operator=(const TileRenderer&) = delete;

  /// Sets qpos/qvel from the state, mj_forward, renders and reads the pixels back into `bgr` (height x width,
  /// CV_8UC3, may be a region of a larger image), top row first. Makes this renderer's context current.
  void render(const TileState& state, cv::Mat& bgr);
  /// Pixel (column, row from the top; sub-pixel) of a world point, through the camera of the last render().
  cv::Point2d project(double x_m, double y_m, double z_m) const;
  /// Metres on screen per pixel in the plane y = 0 (the cart-pole's plane) for the last render().
  double metres_per_pixel() const;
  int width() const { return setup_.width; }
  int height() const { return setup_.height; }
  /// The GL renderer string of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  const std::string& gl_renderer() const { return gl_renderer_; }
  /// The GL version string (e.g. "4.5 (Compatibility Profile) Mesa 22.3.6").
  const std::string& gl_version() const { return gl_version_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const plant::CartPoleModel& model_;
  SceneSetup setup_;
  std::string gl_renderer_, gl_version_;
};

}  // namespace ipbench::render
