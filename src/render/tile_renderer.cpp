#include "render/tile_renderer.hpp"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <mutex>
#include <vector>

namespace ipbench::render {

namespace {

// Context creation is rare; serialising it keeps OSMesa's and MuJoCo's one-time initialisation single-threaded.
std::mutex& creation_mutex() {
  static std::mutex m;
  return m;
}

using PixelStoreFn = void (*)(GLenum, GLint);
using GetStringFn = const GLubyte* (*)(GLenum);

}  // namespace

struct TileRenderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> default_buffer;  // OSMesa needs one; MuJoCo draws into its own off-screen FBO
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjvScene scene;
  mjrContext con;
  mjvCamera camera;
  mjvOption option;
  mjvGLCamera last{};
  std::vector<unsigned char> rgb;  // bottom-up RGB from mjr_readPixels
  cv::Mat flipped;
  bool scene_made = false, context_made = false;

  void make_current(int w, int h) {
    if (OSMesaGetCurrentContext() == context) return;
    if (!OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw RenderError("OSMesaMakeCurrent failed");
  }
};

TileRenderer::TileRenderer(const plant::CartPoleModel& model, const SceneSetup& setup)
    : impl_(std::make_unique<Impl>()), model_(model), setup_(setup) {
  Impl& r = *impl_;
  const int w = setup.width, h = setup.height;
  std::lock_guard<std::mutex> lock(creation_mutex());
  r.m = mj_copyModel(nullptr, model.mj());
  r.d = r.m ? mj_makeData(r.m) : nullptr;
  if (!r.m || !r.d) throw RenderError("cannot copy the MuJoCo model for rendering");
  // The off-screen framebuffer MuJoCo allocates is <visual><global offwidth offheight>; multisampling is
  // <visual><quality offsamples> (each sample costs time on the software rasteriser).
  r.m->vis.global.offwidth = w;
  r.m->vis.global.offheight = h;
  r.m->vis.quality.offsamples = setup.multisample;

  // RGBA, 24-bit depth, 8-bit stencil, no accumulation buffer: what mjr_makeContext needs.
  r.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!r.context) throw RenderError("OSMesaCreateContextExt failed: no off-screen OpenGL context (is libOSMesa installed?)");
  r.default_buffer.assign(static_cast<size_t>(w) * h * 4, 0);
  r.make_current(w, h);
  if (auto get_string = reinterpret_cast<GetStringFn>(OSMesaGetProcAddress("glGetString"))) {
    const GLubyte* s = get_string(GL_RENDERER);
    if (s) gl_renderer_ = reinterpret_cast<const char*>(s);
    const GLubyte* v = get_string(GL_VERSION);
    if (v) gl_version_ = reinterpret_cast<const char*>(v);
  }

  mjv_defaultScene(&r.scene);
  mjv_makeScene(r.m, &r.scene, 200);
  r.scene_made = true;
  mjr_defaultContext(&r.con);
  mjr_makeContext(r.m, &r.con, mjFONTSCALE_100);  // needs the GL context current (above)
  r.context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
  if (r.con.currentBuffer != mjFB_OFFSCREEN || r.con.offWidth < w || r.con.offHeight < h)
    throw RenderError("MuJoCo could not make a " + std::to_string(w) + "x" + std::to_string(h) +
                      " off-screen framebuffer (got " + std::to_string(r.con.offWidth) + "x" +
                      std::to_string(r.con.offHeight) + ")");
  // Rows of w RGB pixels are not 4-byte aligned in general: read back tightly packed.
  if (auto pixel_store = reinterpret_cast<PixelStoreFn>(OSMesaGetProcAddress("glPixelStorei")))
    pixel_store(GL_PACK_ALIGNMENT, 1);

  r.scene.flags[mjRND_SHADOW] = setup.shadows ? 1 : 0;
  r.scene.flags[mjRND_REFLECTION] = setup.reflection ? 1 : 0;
  mjv_defaultOption(&r.option);
  mjv_defaultCamera(&r.camera);
  r.camera.type = mjCAMERA_FREE;
  r.camera.azimuth = 90.0;   // forward = (cos az cos el, sin az cos el, sin el) = +y: +x is to the right
  r.camera.elevation = 0.0;  // level: the plane y = 0 is parallel to the image plane
  r.camera.distance = setup.camera.distance_m;
  r.camera.lookat[0] = setup.camera.lookat_x_m;
  r.camera.lookat[1] = 0.0;
  r.camera.lookat[2] = setup.camera.lookat_z_m;
  r.rgb.assign(static_cast<size_t>(w) * h * 3, 0);
}

TileRenderer::~TileRenderer() {
  Impl& r = *impl_;
  std::lock_guard<std::mutex> lock(creation_mutex());
  if (r.context) {
    // GL objects are freed in their own context.
    OSMesaMakeCurrent(r.context, r.default_buffer.data(), GL_UNSIGNED_BYTE, setup_.width, setup_.height);
    if (r.context_made) mjr_freeContext(&r.con);
  }
  if (r.scene_made) mjv_freeScene(&r.scene);
  if (r.context) OSMesaDestroyContext(r.context);
  if (r.d) mj_deleteData(r.d);
  if (r.m) mj_deleteModel(r.m);
}

void TileRenderer::render(const TileState& s, cv::Mat& bgr) {
  Impl& r = *impl_;
  const int w = setup_.width, h = setup_.height;
  CV_Assert(bgr.rows == h && bgr.cols == w && bgr.type() == CV_8UC3);
  r.make_current(w, h);
  const double sign = model_.hinge_sign();
  r.d->qpos[model_.slide_qpos()] = s.x_m;
  r.d->qpos[model_.hinge_qpos()] = model_.upright_hinge_qpos_rad() + sign * s.theta_rad;
  r.d->qvel[model_.slide_dof()] = s.x_dot_mps;
  r.d->qvel[model_.hinge_dof()] = sign * s.theta_dot_radps;
  mj_forward(r.m, r.d);
  r.camera.lookat[0] = setup_.camera.follow ? s.x_m : setup_.camera.lookat_x_m;
  mjv_updateScene(r.m, r.d, &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  const mjrRect viewport{0, 0, w, h};
  mjr_render(viewport, &r.scene, &r.con);
  mjr_readPixels(r.rgb.data(), nullptr, viewport, &r.con);
  r.last = mjv_averageCamera(&r.scene.camera[0], &r.scene.camera[1]);
  // OpenGL's rows run bottom-up and its pixels are RGB; OpenCV's run top-down and are BGR.
  const cv::Mat gl(h, w, CV_8UC3, r.rgb.data());
  cv::flip(gl, r.flipped, 0);
  cv::cvtColor(r.flipped, bgr, cv::COLOR_RGB2BGR);
}

cv::Point2d TileRenderer::project(double x, double y, double z) const {
  const mjvGLCamera& c = impl_->last;
  const double rel[3] = {x - c.pos[0], y - c.pos[1], z - c.pos[2]};
  const double f[3] = {c.forward[0], c.forward[1], c.forward[2]}, up[3] = {c.up[0], c.up[1], c.up[2]};
  const double right[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
  const double xc = rel[0] * right[0] + rel[1] * right[1] + rel[2] * right[2];
  const double yc = rel[0] * up[0] + rel[1] * up[1] + rel[2] * up[2];
  const double zc = rel[0] * f[0] + rel[1] * f[1] + rel[2] * f[2];
  // mjr_render: glFrustum(center -+ halfwidth, bottom, top, near, far) with halfwidth = aspect (top - bottom) / 2.
  const double half_h = 0.5 * (c.frustum_top - c.frustum_bottom);
  const double half_w = half_h * setup_.width / setup_.height;
  const double xn = c.frustum_near * xc / zc, yn = c.frustum_near * yc / zc;
  return {(xn - (c.frustum_center - half_w)) / (2.0 * half_w) * setup_.width,
          (c.frustum_top - yn) / (2.0 * half_h) * setup_.height};
}

double TileRenderer::metres_per_pixel() const {
  const mjvGLCamera& c = impl_->last;
  const double depth = -c.pos[1] / c.forward[1];  // along forward (+y) from the camera to the plane y = 0
  return (c.frustum_top - c.frustum_bottom) / c.frustum_near * depth / setup_.height;
}

}  // namespace ipbench::render
