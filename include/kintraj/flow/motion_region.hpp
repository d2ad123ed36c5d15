#ifndef KINTRAJ_FLOW_MOTION_REGION_HPP
#define KINTRAJ_FLOW_MOTION_REGION_HPP

/// \file
/// Static-camera acceleration: solve the scene flow only inside the region where the
/// two frames differ, and give the rest of the scene zero motion.
///
/// With a fixed camera (gesture capture, the synthetic dataset), most of the scene is a
/// static background.  Where neither intensity nor depth changes beyond the sensor's
/// noise, the flow is zero; the solver is run on the bounding box of the changed pixels
/// (after a morphological opening that drops isolated noise) grown by a margin that
/// covers the largest expected motion and the solver's support.  This is exact for a
/// static background and wrong for a moving camera: it is an option, off by default.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/core/sensor_noise.hpp"

namespace kintraj::flow {

/// When two pixels count as changed, and how far the solved region extends.
struct motion_region_params {
  float intensity_change = 0.06f;  ///< |I_t1 - I_t| above this is motion (intensity in [0, 1])
  float depth_change_m = 0.03f;    ///< |Z_t1 - Z_t| above this is motion, metres (a few Kinect sigmas at 2 m)
  int opening_radius_px = 1;       ///< opening of the change mask, pixels (drops single-pixel noise)
  int margin_px = 24;              ///< growth of the bounding box, pixels (largest motion + solver support)
  int min_size_px = 48;            ///< smallest solved region side, pixels (pyramid depth)
  /// With a sensor model, depth moved where |Z_t1 - Z_t| > noise_z_score * sqrt 2 * sigma_z(Z_t)
  /// (the difference of two independent readings has deviation sqrt 2 sigma_z), in place of
  /// the absolute `depth_change_m`: the threshold grows with depth as the noise does.
  std::optional<sensor_noise> noise;
  float noise_z_score = 3.09f;     ///< one-sided normal quantile: 1e-3 of static pixels fire (the opening removes them)
  void validate() const {
    if (!(intensity_change > 0) || !(depth_change_m > 0) || opening_radius_px < 0 || margin_px < 0 || min_size_px < 8 ||
        !(noise_z_score > 0))
      throw invalid_argument("motion_region_params: thresholds must be > 0, radius and margin >= 0, min_size >= 8");
    if (noise) noise->validate();
  }
};

/// An axis-aligned pixel rectangle [x, x + width) x [y, y + height).
struct pixel_rect {
  int x = 0, y = 0, width = 0, height = 0;
  bool empty() const noexcept { return width <= 0 || height <= 0; }
  bool operator==(const pixel_rect&) const = default;
};

/// The rectangle of frame pixels to solve, or an empty rectangle when nothing moved.
inline pixel_rect motion_region(const rgbd_frame& t, const rgbd_frame& t1, const motion_region_params& p = {}) {
  p.validate();
  if (t.width() != t1.width() || t.height() != t1.height())
    throw invalid_argument("motion_region: frames differ in size");
  const int w = t.width(), h = t.height();
  cv::Mat mask(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const float z0 = t.depth_m(x, y), z1 = t1.depth_m(x, y);
      if (std::isnan(z0)) {  // no depth in frame t: no scene flow to find here, whatever the colour does
        m[x] = 0;
        continue;
      }
      const float limit = p.noise ? p.noise_z_score * 1.41421356f * static_cast<float>(p.noise->sigma_m(z0)) : p.depth_change_m;
      const bool depth_moved = std::isnan(z0) != std::isnan(z1) ? false : std::abs(z1 - z0) > limit;
      m[x] = (depth_moved || std::abs(t1.intensity(x, y) - t.intensity(x, y)) > p.intensity_change) ? 255 : 0;
    }
  }
  if (p.opening_radius_px > 0) {
    const int k = 2 * p.opening_radius_px + 1;
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
  }
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return {};
  int x0 = box.x - p.margin_px, y0 = box.y - p.margin_px;
  int x1 = box.x + box.width + p.margin_px, y1 = box.y + box.height + p.margin_px;
  auto grow = [](int& a, int& b, int lo, int hi, int min_side) {
    if (b - a < min_side) {
      const int c = (a + b) / 2;
      a = c - min_side / 2;
      b = a + min_side;
    }
    if (a < lo) b += lo - a, a = lo;
    if (b > hi) a -= b - hi, b = hi;
    a = std::max(a, lo);
  };
  grow(x0, x1, 0, w, p.min_size_px);
  grow(y0, y1, 0, h, p.min_size_px);
  return {x0, y0, x1 - x0, y1 - y0};
}

/// The part `r` of a frame, with the camera's principal point moved so every pixel keeps its ray.
inline rgbd_frame crop(const rgbd_frame& f, const pixel_rect& r) {
  if (r.empty() || r.x < 0 || r.y < 0 || r.x + r.width > f.width() || r.y + r.height > f.height())
    throw invalid_argument("crop: rectangle outside the frame");
  rgbd_frame c;
  c.camera = f.camera;
  c.camera.cx -= r.x;
  c.camera.cy -= r.y;
  c.timestamp_s = f.timestamp_s;
  c.intensity = image<float>(r.width, r.height);
  c.depth_m = image<float>(r.width, r.height);
  if (!f.colour.empty()) c.colour = image<rgb8>(r.width, r.height);
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      c.intensity(x, y) = f.intensity(r.x + x, r.y + y);
      c.depth_m(x, y) = f.depth_m(r.x + x, r.y + y);
      if (!f.colour.empty()) c.colour(x, y) = f.colour(r.x + x, r.y + y);
    }
  return c;
}

/// `solver.solve(t, t1)` restricted to `motion_region(t, t1, p)`: inside it the solver's
/// flow, outside it zero motion where frame t has depth (NaN where it has none).
/// `region_out`, when given, receives the rectangle solved.
template <class Solver>
scene_flow_field solve_in_motion_region(Solver& solver, const rgbd_frame& t, const rgbd_frame& t1,
                                        const motion_region_params& p = {}, pixel_rect* region_out = nullptr) {
  const pixel_rect r = motion_region(t, t1, p);
  if (region_out) *region_out = r;
  if (r.width == t.width() && r.height == t.height()) return solver.solve(t, t1);
  scene_flow_field out(t.width(), t.height());
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x)
      if (!std::isnan(t.depth_m(x, y))) out.set(x, y, Eigen::Vector3f::Zero());
  if (r.empty()) return out;
  const rgbd_frame ct = crop(t, r);
  if (ct.valid_depth_count() == 0) return out;
  const scene_flow_field inner = solver.solve(ct, crop(t1, r));
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      out.vx(r.x + x, r.y + y) = inner.vx(x, y);
      out.vy(r.x + x, r.y + y) = inner.vy(x, y);
      out.vz(r.x + x, r.y + y) = inner.vz(x, y);
    }
  return out;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_MOTION_REGION_HPP
