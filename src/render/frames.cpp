#include "render/frames.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace ipbench::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kFailRed(40, 40, 230), kArrow(255, 60, 255);
const cv::Scalar kChartBg(28, 28, 28), kGridGrey(70, 70, 70), kAxisGrey(150, 150, 150), kEmpty(18, 18, 18);

// Tableau-like palette without orange (the pole is orange, and the pixel test segments it).
// Red comes last: FAILED is red.
const cv::Scalar kPalette[] = {{180, 119, 31}, {44, 160, 44}, {189, 103, 148}, {207, 190, 23}, {194, 119, 227},
                               {75, 86, 140}, {127, 127, 127}, {34, 189, 188}, {40, 39, 214}};

// Text with a dark outline so it reads on any background.
void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour, int thickness = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kBlack, thickness + 2, cv::LINE_AA);
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

// A step of 1, 2 or 5 x 10^k giving about `target` ticks over `span`.
double nice_step(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

}  // namespace

VideoPlan::VideoPlan(const sim::Scenario& s, const plant::CartPoleModel& model, const VideoOptions& o,
                     std::vector<Track> tracks)
    : scenario_(s), model_(model), options_(o), tracks_(std::move(tracks)) {
  if (tracks_.empty()) throw ConfigError(s.file + ": controllers: nothing to render");
  for (const auto& tr : tracks_)
    for (const char* c : {"t", "x", "x_dot", "theta", "theta_dot", "u", "F"})
      if (std::find(tr.run->columns.begin(), tr.run->columns.end(), c) == tr.run->columns.end())
        throw std::logic_error(std::string("render: trace of ") + tr.name + " has no column " + c);
  frames_ = static_cast<int>(std::llround(s.duration_s * o.fps));
  if (frames_ < 1) frames_ = 1;
  const int n = static_cast<int>(tracks_.size());
  columns_ = o.layout == "row" ? n : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)) - 1e-9));
  rows_ = (n + columns_ - 1) / columns_;
  frame_size_ = cv::Size(columns_ * o.tile_width, rows_ * o.tile_height + o.chart_height_px);
  chart_rect_ = cv::Rect(0, rows_ * o.tile_height, frame_size_.width, o.chart_height_px);

  // Ranges over every run: the chart's theta axis, the arrow's force scale, the fixed camera's x span.
  double x_lo = 0.0, x_hi = 0.0, theta_max = 0.0;
  const double dt = model.timestep_s();
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const auto& r = *tracks_[i].run;
    for (std::size_t k = 0; k < r.rows; ++k) {
      const double x = value(i, k, "x"), th = value(i, k, "theta"), t = value(i, k, "t");
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
      theta_max = std::max(theta_max, std::abs(th));
      const double force = value(i, k, "F") - s.disturbances.impulse_Ns(t, t + dt) / dt;
      max_force_N_ = std::max(max_force_N_, std::abs(force));
    }
  }
  theta_limit_ = std::max(1.15 * theta_max, 1e-3);

  // The camera: one for every tile, level, looking along +y at the cart-pole's plane (docs/render.md).
  const double fovy = model.mj()->vis.global.fovy * kPi / 180.0;
  const double tan_half = std::tan(0.5 * fovy);
  const double aspect = static_cast<double>(o.tile_width) / o.tile_height;
  const double pole = 2.0 * model.parameters().pole_com_length_m;  // hinge to tip for a uniform pole
  const double z = o.height_m, m = o.margin_m;
  const double need_half_h = std::max(pole + m - z, z + 0.1 + m);  // pole tip and the cart's underside in view
  scene_.width = o.tile_width;
  scene_.height = o.tile_height;
  scene_.shadows = o.shadows;
  scene_.reflection = o.reflection;
  scene_.multisample = o.multisample;
  scene_.camera.follow = o.follow;
  scene_.camera.lookat_z_m = z;
  double need_half_w;
  if (o.follow) {
    scene_.camera.lookat_x_m = 0.0;
    need_half_w = pole + m;
  } else {
    // Frame the whole rail when it is limited, else every cart's excursion.
    double lo = model.rail_min_m(), hi = model.rail_max_m();
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = x_lo - pole;
      hi = x_hi + pole;
    }
    scene_.camera.lookat_x_m = 0.5 * (lo + hi);
    need_half_w = 0.5 * (hi - lo) + m;
  }
  scene_.camera.distance_m =
      o.distance_m > 0 ? o.distance_m : std::max(need_half_w / (tan_half * aspect), need_half_h / tan_half);
  if (o.chart_height_px > 0) draw_chart();
}

cv::Rect VideoPlan::tile_rect(std::size_t i) const {
  const int c = static_cast<int>(i) % columns_, r = static_cast<int>(i) / columns_;
  return {c * options_.tile_width, r * options_.tile_height, options_.tile_width, options_.tile_height};
}

int VideoPlan::column_index(std::size_t i, const std::string& name) const {
  const auto& cols = tracks_[i].run->columns;
  return static_cast<int>(std::find(cols.begin(), cols.end(), name) - cols.begin());
}

std::size_t VideoPlan::row(std::size_t i, double t) const {
  const auto& r = *tracks_[i].run;
  if (r.rows == 0) return 0;
  const double k = std::llround(t / model_.timestep_s());
  return static_cast<std::size_t>(std::clamp<double>(k, 0.0, static_cast<double>(r.rows - 1)));
}

double VideoPlan::value(std::size_t i, std::size_t row, const std::string& column) const {
  const auto& r = *tracks_[i].run;
  if (r.rows == 0) return 0.0;
  return r.data[row * r.columns.size() + static_cast<std::size_t>(column_index(i, column))];
}

TileState VideoPlan::state(std::size_t i, double t) const {
  const std::size_t k = row(i, t);
  return {value(i, k, "x"), value(i, k, "x_dot"), value(i, k, "theta"), value(i, k, "theta_dot")};
}

bool VideoPlan::failed_at(std::size_t i, double t) const {
  const auto& r = *tracks_[i].run;
  return r.failure != sim::FailureReason::none && t >= r.failure_time_s - 0.5 * model_.timestep_s();
}

ArrowState VideoPlan::arrow(std::size_t i, double t) const {
  ArrowState a;
  // An ideal impulse lasts one step: keep its arrow on screen for a while so it can be seen.
  for (const auto& d : scenario_.disturbances.items())
    if (d.type == sim::DisturbanceType::impulse && t >= d.start_s && t < d.start_s + options_.impulse_arrow_s) {
      a.active = a.impulse = true;
      a.value += d.impulse_Ns;
    }
  if (a.active) return a;
  if (failed_at(i, t)) return a;
  const std::size_t k = row(i, t);
  const double tk = value(i, k, "t"), dt = model_.timestep_s();
  const double force = value(i, k, "F") - scenario_.disturbances.impulse_Ns(tk, tk + dt) / dt;
  if (std::abs(force) > 1e-9) {
    a.active = true;
    a.value = force;
  }
  return a;
}

cv::Scalar VideoPlan::colour(std::size_t i) const { return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]; }

double VideoPlan::chart_x(double t) const {
  return plot_.x + plot_.width * std::clamp(t / scenario_.duration_s, 0.0, 1.0);
}

double VideoPlan::chart_y(double theta) const {
  return plot_.y + 0.5 * plot_.height * (1.0 - std::clamp(theta / theta_limit_, -1.0, 1.0));
}

void VideoPlan::draw_chart() {
  const int w = chart_rect_.width, h = chart_rect_.height;
  chart_ = cv::Mat(h, w, CV_8UC3, kChartBg);
  const double fs = std::clamp(h / 320.0, 0.33, 0.6);  // font scale
  const int left = static_cast<int>(std::lround(110 * fs / 0.5)), right = 12;
  const int top = static_cast<int>(std::lround(26 * fs / 0.5)), bottom = static_cast<int>(std::lround(26 * fs / 0.5)) + 2;
  plot_ = cv::Rect(left, top, std::max(w - left - right, 10), std::max(h - top - bottom, 10));
  // Time grid and labels.
  const double T = scenario_.duration_s;
  const double ts = nice_step(T, std::max(2, plot_.width / 90));
  for (double t = 0; t <= T + 1e-9; t += ts) {
    const int x = static_cast<int>(std::lround(chart_x(t)));
    cv::line(chart_, {x, plot_.y}, {x, plot_.y + plot_.height}, kGridGrey, 1);
    cv::putText(chart_, fmt::format("{:g}", t), {x - 6, plot_.y + plot_.height + static_cast<int>(18 * fs / 0.5)},
                cv::FONT_HERSHEY_SIMPLEX, fs, kAxisGrey, 1, cv::LINE_AA);
  }
  // Theta grid: zero and +-limit.
  for (double v : {-theta_limit_, 0.0, theta_limit_}) {
    const int y = static_cast<int>(std::lround(chart_y(v)));
    cv::line(chart_, {plot_.x, y}, {plot_.x + plot_.width, y}, v == 0.0 ? kAxisGrey : kGridGrey, 1);
    cv::putText(chart_, fmt::format("{:+.3g}", v), {4, y + 5}, cv::FONT_HERSHEY_SIMPLEX, fs, kAxisGrey, 1, cv::LINE_AA);
  }
  cv::putText(chart_, "theta [rad]", {4, static_cast<int>(18 * fs / 0.5)}, cv::FONT_HERSHEY_SIMPLEX, fs, kAxisGrey, 1,
              cv::LINE_AA);
  cv::putText(chart_, "t [s]", {static_cast<int>(chart_x(0)) + static_cast<int>(14 * fs / 0.5),
                                 plot_.y + plot_.height + static_cast<int>(18 * fs / 0.5)},
              cv::FONT_HERSHEY_SIMPLEX, fs, kAxisGrey, 1, cv::LINE_AA);
  // One curve per run, one point per pixel column (the largest |theta| in the column keeps peaks visible).
  const double dt = model_.timestep_s();
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const auto& r = *tracks_[i].run;
    std::vector<cv::Point> pts;
    std::size_t k = 0;
    for (int px = 0; px <= plot_.width && k < r.rows; ++px) {
      const double t1 = T * (px + 1) / plot_.width;
      double best = value(i, k, "theta");
      while (k < r.rows && k * dt < t1) {
        const double th = value(i, k, "theta");
        if (std::abs(th) > std::abs(best)) best = th;
        ++k;
      }
      pts.emplace_back(plot_.x + px, static_cast<int>(std::lround(chart_y(best))));
    }
    if (pts.size() > 1) cv::polylines(chart_, pts, false, colour(i), 2, cv::LINE_AA);
    if (r.failure != sim::FailureReason::none && !pts.empty())
      cv::drawMarker(chart_, pts.back(), kFailRed, cv::MARKER_TILTED_CROSS, 12, 2);
  }
  // Legend along the top, after the axis label, as far as it fits (each tile also shows its name and colour).
  int lx = left;
  const int ly = static_cast<int>(18 * fs / 0.5);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    int base = 0;
    const std::string label = tracks_[i].name + (tracks_[i].run->failure != sim::FailureReason::none ? " (FAILED)" : "");
    const cv::Size ts2 = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base);
    if (lx + 24 + ts2.width > w) break;
    cv::line(chart_, {lx, ly - 5}, {lx + 18, ly - 5}, colour(i), 3);
    cv::putText(chart_, label, {lx + 24, ly}, cv::FONT_HERSHEY_SIMPLEX, fs, kWhite, 1, cv::LINE_AA);
    lx += 24 + ts2.width + 20;
  }
}

FramePainter::FramePainter(const VideoPlan& plan) : plan_(plan), renderer_(plan.model(), plan.scene()) {}

void FramePainter::paint(int k, cv::Mat& frame) {
  CV_Assert(frame.size() == plan_.frame_size() && frame.type() == CV_8UC3);
  const double t = plan_.frame_time(k);
  for (std::size_t i = 0; i < static_cast<std::size_t>(plan_.columns() * plan_.rows()); ++i) {
    cv::Mat tile = frame(plan_.tile_rect(i));
    if (i >= plan_.track_count()) {
      tile.setTo(kEmpty);
      continue;
    }
    renderer_.render(plan_.state(i, t), tile);
    overlay(i, t, tile);
  }
  if (plan_.options().chart_height_px > 0) {
    cv::Mat chart = frame(plan_.chart_rect());
    plan_.chart_background().copyTo(chart);
    const int x = static_cast<int>(std::lround(plan_.chart_x(t)));
    cv::line(chart, {x, static_cast<int>(plan_.chart_y(1e9))}, {x, static_cast<int>(plan_.chart_y(-1e9))}, kWhite, 1);
    for (std::size_t i = 0; i < plan_.track_count(); ++i) {
      if (plan_.failed_at(i, t)) continue;  // its curve ends in a cross at the failure
      const double th = plan_.value(i, plan_.row(i, t), "theta");
      cv::circle(chart, {x, static_cast<int>(std::lround(plan_.chart_y(th)))}, 4, plan_.colour(i), -1, cv::LINE_AA);
    }
  }
}

void FramePainter::overlay(std::size_t i, double t, cv::Mat& tile) {
  const double fs = std::clamp(tile.rows / 480.0 * 0.6, 0.35, 1.2);
  const int line = static_cast<int>(std::lround(fs * 38));
  const int x0 = static_cast<int>(std::lround(fs * 16));
  const std::size_t k = plan_.row(i, t);
  const double theta = plan_.value(i, k, "theta"), u = plan_.value(i, k, "u");
  const Track& tr = plan_.track(i);
  // Name with the chart colour, then time, theta and u of the recorded step shown.
  cv::rectangle(tile, {x0, line / 2}, {x0 + line / 2, line}, plan_.colour(i), -1);
  text(tile, tr.name, {x0 + line, line}, fs * 1.1, kWhite, fs < 0.5 ? 1 : 2);
  text(tile, fmt::format("t = {:.2f} s", t), {x0, 2 * line}, fs, kWhite);
  text(tile, fmt::format("theta = {:+.4f} rad ({:+.2f} deg)", theta, theta * 180.0 / kPi), {x0, 3 * line}, fs, kWhite);
  text(tile, fmt::format("u = {:+.3f} N", u), {x0, 4 * line}, fs, kWhite);

  const ArrowState a = plan_.arrow(i, t);
  if (a.active) {
    // Arrow beside the cart, pointing the way the disturbance pushes; length proportional to the force.
    const TileState s = plan_.state(i, t);
    const double mpp = renderer_.metres_per_pixel();
    const double dir = a.value >= 0 ? 1.0 : -1.0;
    const double gap_m = 0.13;  // clear of the built-in cart's half length (0.1 m)
    const double full = 0.2 * tile.cols;
    const double len = a.impulse || plan_.max_force_N() <= 0
                           ? full
                           : std::max(0.25 * full, full * std::abs(a.value) / plan_.max_force_N());
    const cv::Point2d tip = renderer_.project(s.x_m - dir * gap_m, 0.0, 0.0);
    const cv::Point2d tail(tip.x - dir * len, tip.y);
    cv::arrowedLine(tile, tail, tip, kArrow, std::max(2, static_cast<int>(std::lround(fs * 6))), cv::LINE_AA, 0, 0.3);
    const std::string label = a.impulse ? fmt::format("J = {:g} N s", a.value) : fmt::format("F = {:+.2f} N", a.value);
    int base = 0;
    const cv::Size sz = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base);
    const double lx = std::min(tail.x, tip.x) + 0.5 * (len - sz.width);
    text(tile, label, {static_cast<int>(lx), static_cast<int>(tip.y - 0.05 / mpp - 8)}, fs, kArrow);
  }
  if (plan_.failed_at(i, t)) {
    const auto& r = *tr.run;
    int base = 0;
    const double big = fs * 2.5;
    const cv::Size sz = cv::getTextSize("FAILED", cv::FONT_HERSHEY_SIMPLEX, big, 4, &base);
    text(tile, "FAILED", {(tile.cols - sz.width) / 2, tile.rows / 2}, big, kFailRed, 4);
    const std::string why = fmt::format("{} at t = {:.3f} s", sim::failure_reason_name(r.failure), r.failure_time_s);
    const cv::Size sz2 = cv::getTextSize(why, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base);
    text(tile, why, {(tile.cols - sz2.width) / 2, tile.rows / 2 + line}, fs, kFailRed);
  }
}

}  // namespace ipbench::render
