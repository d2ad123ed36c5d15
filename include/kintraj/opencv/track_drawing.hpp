#ifndef KINTRAJ_OPENCV_TRACK_DRAWING_HPP
#define KINTRAJ_OPENCV_TRACK_DRAWING_HPP

/// \file
/// Drawing 3D+t trajectories: over a frame coloured by depth with a colour bar (as
/// Wang et al. 2011, Fig. 2 and Castillo et al.'s figures draw them), and in an
/// oblique 3-D view; the pieces and a one-image figure of both.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "kintraj/detail/figure_text.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"

namespace kintraj::opencv {

/// How trajectories are drawn.  The depth range is found from the points when a bound is NaN.
struct track_drawing_options {
  double min_depth_m = std::numeric_limits<double>::quiet_NaN();  ///< colour of the nearest: the map's top
  double max_depth_m = std::numeric_limits<double>::quiet_NaN();  ///< colour of the farthest: the map's bottom
  int colormap = cv::COLORMAP_JET;  ///< near = red, far = blue with JET
  int thickness = 1;                ///< pixels
  bool mark_last = true;            ///< a dot at each track's last point (its current position)
  double yaw_rad = 0.6;             ///< 3-D view: turn about the vertical axis
  double pitch_rad = 0.45;          ///< 3-D view: tilt towards the viewer
};

/// [z_min, z_max] of all points (metres), or the options' bounds where set; a degenerate
/// range is widened by 1 cm either side.  (1, 2) when there are no points.
inline std::pair<double, double> depth_range(const std::vector<trajectory>& tracks,
                                             const track_drawing_options& o = {}) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& t : tracks)
    for (const auto& p : t.points)
      if (std::isfinite(p.z())) {
        lo = std::min(lo, p.z());
        hi = std::max(hi, p.z());
      }
  if (!std::isfinite(lo)) lo = 1, hi = 2;
  if (std::isfinite(o.min_depth_m)) lo = o.min_depth_m;
  if (std::isfinite(o.max_depth_m)) hi = o.max_depth_m;
  if (!(hi - lo > 1e-9)) lo -= 0.01, hi += 0.01;
  return {lo, hi};
}

/// The colour (B, G, R) of depth z in [lo, hi]: the colour map at 255 (lo, near) down to 0 (hi, far).
inline cv::Vec3b depth_colour(double z, std::pair<double, double> range, int colormap = cv::COLORMAP_JET) {
  const double t = std::clamp((range.second - z) / (range.second - range.first), 0.0, 1.0);
  cv::Mat1b v(1, 1, static_cast<unsigned char>(std::lround(255 * t)));
  cv::Mat3b c;
  cv::applyColorMap(v, c, colormap);
  return c(0, 0);
}

namespace detail {
/// The 256 colours of a map, index 255 = near.
inline cv::Mat3b colour_table(int colormap) {
  cv::Mat1b ramp(1, 256);
  for (int i = 0; i < 256; ++i) ramp(0, i) = static_cast<unsigned char>(i);
  cv::Mat3b lut;
  cv::applyColorMap(ramp, lut, colormap);
  return lut;
}
inline cv::Vec3b lookup(const cv::Mat3b& lut, double z, std::pair<double, double> range) {
  const double t = std::clamp((range.second - z) / (range.second - range.first), 0.0, 1.0);
  return lut(0, static_cast<int>(std::lround(255 * t)));
}
inline cv::Scalar scalar(const cv::Vec3b& c) { return {double(c[0]), double(c[1]), double(c[2])}; }
}  // namespace detail

/// Draws every track's pixels as a polyline on `bgr` (CV_8UC3), each segment in the colour of
/// the depth of its later point.  With `up_to_frame` >= 0 only the points of frames <= it are
/// drawn (for videos: the tracks as they were then).
inline void draw_tracks(cv::Mat& bgr, const std::vector<trajectory>& tracks, std::pair<double, double> range,
                        const track_drawing_options& o = {}, int up_to_frame = -1) {
  if (bgr.type() != CV_8UC3) throw invalid_argument("draw_tracks: the image must be CV_8UC3");
  const cv::Mat3b lut = detail::colour_table(o.colormap);
  constexpr int shift = 4;  // sub-pixel drawing, 1/16 px
  auto at = [](const Eigen::Vector2f& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * (1 << shift))), static_cast<int>(std::lround(p.y() * (1 << shift))));
  };
  for (const auto& t : tracks) {
    if (t.pixels.size() != t.points.size() || t.empty()) continue;
    std::size_t n = t.size();
    if (up_to_frame >= 0) {
      if (up_to_frame < t.start_frame) continue;
      n = std::min<std::size_t>(n, static_cast<std::size_t>(up_to_frame - t.start_frame) + 1);
    }
    for (std::size_t i = 1; i < n; ++i)
      cv::line(bgr, at(t.pixels[i - 1]), at(t.pixels[i]), detail::scalar(detail::lookup(lut, t.points[i].z(), range)),
               o.thickness, cv::LINE_AA, shift);
    if (o.mark_last)
      cv::circle(bgr, at(t.pixels[n - 1]), std::max(1, o.thickness) << shift,
                 detail::scalar(detail::lookup(lut, t.points[n - 1].z(), range)), cv::FILLED, cv::LINE_AA, shift);
  }
}

/// A vertical colour bar `height` pixels tall with the near depth at the top, labelled in metres.
/// The labels are scaled to fit its 70-pixel width (`texts`, when given, receives their boxes).
inline cv::Mat draw_colour_bar(int height, std::pair<double, double> range, int colormap = cv::COLORMAP_JET,
                               kintraj::detail::text_log* texts = nullptr) {
  const int width = 70, bar = 16, margin = 10;
  cv::Mat out(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Mat3b lut = detail::colour_table(colormap);
  const int top = margin, bottom = std::max(top + 1, height - margin);
  for (int y = top; y < bottom; ++y) {
    const double z = range.first + (range.second - range.first) * (y - top) / std::max(1, bottom - 1 - top);
    cv::line(out, {4, y}, {4 + bar, y}, detail::scalar(detail::lookup(lut, z, range)));
  }
  for (int k = 0; k <= 4; ++k) {
    const int y = top + (bottom - 1 - top) * k / 4;
    char label[32];
    std::snprintf(label, sizeof label, "%.2f m", range.first + (range.second - range.first) * k / 4.0);
    cv::line(out, {4 + bar, y}, {8 + bar, y}, cv::Scalar(0, 0, 0));
    kintraj::detail::put_text_fitted(out, label, {10 + bar, std::clamp(y + 4, 10, height - 2)}, 0.8, cv::Scalar(0, 0, 0), texts,
                                     width - 12 - bar, cv::FONT_HERSHEY_PLAIN);
  }
  return out;
}

/// An oblique orthographic 3-D view (`size`, white background) of the tracks' points: the
/// camera frame (x right, y down, z forward) turned by yaw about y and pitch about x around the
/// points' centroid, scaled to fit, with an axis triad; segments coloured by depth.
/// Its label is scaled to fit the view (`texts`, when given, receives the text boxes).
inline cv::Mat draw_tracks_3d(const std::vector<trajectory>& tracks, cv::Size size, std::pair<double, double> range,
                              const track_drawing_options& o = {}, kintraj::detail::text_log* texts = nullptr) {
  cv::Mat out(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(o.pitch_rad, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(o.yaw_rad, Eigen::Vector3d::UnitY())).toRotationMatrix();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const auto& t : tracks)
    for (const auto& p : t.points)
      if (p.allFinite()) centroid += p, ++n;
  if (n == 0) return out;
  centroid /= static_cast<double>(n);
  double extent = 1e-6;
  for (const auto& t : tracks)
    for (const auto& p : t.points)
      if (p.allFinite()) {
        const Eigen::Vector3d q = R * (p - centroid);
        extent = std::max({extent, std::abs(q.x()), std::abs(q.y())});
      }
  const double scale = 0.42 * std::min(size.width, size.height) / extent;
  constexpr int shift = 4;
  auto to_px = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = R * (p - centroid);
    return cv::Point(static_cast<int>(std::lround((size.width / 2.0 + scale * q.x()) * (1 << shift))),
                     static_cast<int>(std::lround((size.height / 2.0 + scale * q.y()) * (1 << shift))));
  };
  const cv::Mat3b lut = detail::colour_table(o.colormap);
  for (const auto& t : tracks)
    for (std::size_t i = 1; i < t.size(); ++i)
      if (t.points[i - 1].allFinite() && t.points[i].allFinite())
        cv::line(out, to_px(t.points[i - 1]), to_px(t.points[i]),
                 detail::scalar(detail::lookup(lut, t.points[i].z(), range)), o.thickness, cv::LINE_AA, shift);
  // Axis triad in a corner, 10 % of the view's extent long.
  const double axis = 0.1 * extent;
  const char* names[3] = {"x", "y", "z"};
  const cv::Scalar colours[3] = {cv::Scalar(0, 0, 200), cv::Scalar(0, 150, 0), cv::Scalar(200, 0, 0)};
  const int corner = std::min(40, std::min(size.width, size.height) / 4);
  const cv::Point origin(corner, size.height - corner);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d d = R * (axis * Eigen::Vector3d::Unit(k));
    const cv::Point tip(origin.x + static_cast<int>(std::lround(scale * d.x())),
                        origin.y + static_cast<int>(std::lround(scale * d.y())));
    cv::arrowedLine(out, origin, tip, colours[k], 1, cv::LINE_AA, 0, 0.2);
    kintraj::detail::put_text_fitted(out, names[k], tip + cv::Point(3, 3), 0.9, colours[k], texts, 0, cv::FONT_HERSHEY_PLAIN);
  }
  char label[48];
  std::snprintf(label, sizeof label, "3-D view, axes %.0f mm", 1000 * axis);
  kintraj::detail::put_text_fitted(out, label, {4, 14}, 0.9, cv::Scalar(0, 0, 0), texts, size.width - 8, cv::FONT_HERSHEY_PLAIN);
  return out;
}

/// One figure: the tracks over `frame_bgr` (drawn on a copy), the depth colour bar, and the
/// oblique 3-D view (a square as tall as the frame), side by side; no text is cut off at any
/// frame size (`texts`, when given, receives every text box).
inline cv::Mat track_figure(const cv::Mat& frame_bgr, const std::vector<trajectory>& tracks,
                            const track_drawing_options& o = {}, kintraj::detail::text_log* texts = nullptr) {
  if (frame_bgr.type() != CV_8UC3 || frame_bgr.empty())
    throw invalid_argument("track_figure: the frame must be a non-empty CV_8UC3 image");
  const auto range = depth_range(tracks, o);
  cv::Mat over = frame_bgr.clone();
  draw_tracks(over, tracks, range, o);
  cv::Mat out;
  cv::hconcat(std::vector<cv::Mat>{over, draw_colour_bar(over.rows, range, o.colormap, texts),
                                   draw_tracks_3d(tracks, {over.rows, over.rows}, range, o, texts)},
              out);
  return out;
}

}  // namespace kintraj::opencv

#endif  // KINTRAJ_OPENCV_TRACK_DRAWING_HPP
