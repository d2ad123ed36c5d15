#ifndef KINTRAJ_OPENCV_CONVERT_HPP
#define KINTRAJ_OPENCV_CONVERT_HPP

/// \file
/// Conversions between kintraj images / frames and `cv::Mat`.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"

namespace kintraj {

namespace detail {
template <class T>
constexpr int cv_type_of() {
  if constexpr (std::is_same_v<T, float>) return CV_32FC1;
  else if constexpr (std::is_same_v<T, double>) return CV_64FC1;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return CV_8UC1;
  else if constexpr (std::is_same_v<T, std::uint16_t>) return CV_16UC1;
  else if constexpr (std::is_same_v<T, std::int32_t>) return CV_32SC1;
  else if constexpr (std::is_same_v<T, rgb8>) return CV_8UC3;
  else static_assert(sizeof(T) == 0, "no cv::Mat type for this pixel type");
}
inline std::string mat_description(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " " + cv::typeToString(m.type());
}
}  // namespace detail

/// A `cv::Mat` header viewing `img`'s pixels (no copy; `img` must outlive it).
/// For `rgb8` the Mat's channels are in R, G, B order.
template <class T>
cv::Mat as_mat(image<T>& img) {
  return cv::Mat(img.height(), img.width(), detail::cv_type_of<T>(), img.data(),
                 static_cast<std::size_t>(img.stride()) * sizeof(T));
}
template <class T>
cv::Mat as_mat(const image<T>& img) {
  return cv::Mat(img.height(), img.width(), detail::cv_type_of<T>(), const_cast<T*>(img.data()),
                 static_cast<std::size_t>(img.stride()) * sizeof(T));
}

/// A deep copy of a single-channel (or CV_8UC3 for rgb8) Mat of exactly T's type.
/// Throws `invalid_argument` on a type mismatch.
template <class T>
image<T> to_image(const cv::Mat& m) {
  if (m.type() != detail::cv_type_of<T>())
    throw invalid_argument("to_image: expected " + cv::typeToString(detail::cv_type_of<T>()) + ", got " +
                           detail::mat_description(m));
  image<T> out(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) {
    const T* src = m.ptr<T>(y);
    std::copy(src, src + m.cols, out.row(y));
  }
  return out;
}

/// Builds an `rgbd_frame` from a colour image (CV_8UC3 in OpenCV's B, G, R order,
/// or CV_8UC1 grey) and a 16-bit depth image (units of 1 / camera.depth_scale
/// metres, 0 = missing).  `colour_name` / `depth_name` name the sources in
/// errors (file paths when read from disk).  Throws `file_error` naming the
/// source: 8-bit or float depth where 16-bit is needed, sizes that differ,
/// colour of an unsupported type.
inline rgbd_frame make_rgbd_frame(const cv::Mat& colour, const cv::Mat& depth16,
                                  const pinhole_camera<double>& camera, const std::string& colour_name = "colour",
                                  const std::string& depth_name = "depth") {
  camera.validate();
  if (colour.empty()) throw file_error(colour_name, "empty colour image");
  if (depth16.empty()) throw file_error(depth_name, "empty depth image");
  if (depth16.type() != CV_16UC1)
    throw file_error(depth_name, "depth must be 16-bit single-channel (CV_16UC1), got " +
                                     detail::mat_description(depth16) +
                                     (depth16.depth() == CV_8U ? " (8-bit depth cannot hold metric depth)" : ""));
  if (colour.type() != CV_8UC3 && colour.type() != CV_8UC1 && colour.type() != CV_8UC4)
    throw file_error(colour_name, "colour must be 8-bit grey, BGR or BGRA, got " + detail::mat_description(colour));
  if (colour.size() != depth16.size())
    throw file_error(depth_name, "depth is " + std::to_string(depth16.cols) + "x" + std::to_string(depth16.rows) +
                                     " but colour " + colour_name + " is " + std::to_string(colour.cols) + "x" +
                                     std::to_string(colour.rows));
  cv::Mat bgr;
  if (colour.type() == CV_8UC1) cv::cvtColor(colour, bgr, cv::COLOR_GRAY2BGR);
  else if (colour.type() == CV_8UC4) cv::cvtColor(colour, bgr, cv::COLOR_BGRA2BGR);
  else bgr = colour;

  rgbd_frame f;
  f.camera = camera;
  const int w = colour.cols, h = colour.rows;
  f.intensity = image<float>(w, h);
  f.depth_m = image<float>(w, h);
  f.colour = image<rgb8>(w, h);
  const float inv_scale = static_cast<float>(1.0 / camera.depth_scale);
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < h; ++y) {
    const cv::Vec3b* c = bgr.ptr<cv::Vec3b>(y);
    const std::uint16_t* d = depth16.ptr<std::uint16_t>(y);
    for (int x = 0; x < w; ++x) {
      const rgb8 px{c[x][2], c[x][1], c[x][0]};
      f.colour(x, y) = px;
      f.intensity(x, y) = (0.299f * px.r + 0.587f * px.g + 0.114f * px.b) / 255.f;
      f.depth_m(x, y) = d[x] == 0 ? nan : static_cast<float>(d[x]) * inv_scale;
    }
  }
  return f;
}

/// The frame's depth as 16-bit units of 1 / camera.depth_scale metres (0 = missing;
/// values beyond 65535 units saturate to 0 = missing, never wrap).
inline cv::Mat depth_to_mat16(const image<float>& depth_m, double depth_scale) {
  cv::Mat out(depth_m.height(), depth_m.width(), CV_16UC1);
  for (int y = 0; y < depth_m.height(); ++y) {
    std::uint16_t* d = out.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth_m.width(); ++x) {
      const double units = std::round(static_cast<double>(depth_m(x, y)) * depth_scale);
      d[x] = (std::isnan(units) || units <= 0 || units > 65535) ? 0 : static_cast<std::uint16_t>(units);
    }
  }
  return out;
}

/// The frame's colour as CV_8UC3 B, G, R (from `colour`, else grey from `intensity`).
inline cv::Mat colour_to_mat_bgr(const rgbd_frame& f) {
  cv::Mat out(f.height(), f.width(), CV_8UC3);
  for (int y = 0; y < f.height(); ++y) {
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < f.width(); ++x) {
      if (!f.colour.empty()) {
        const rgb8 c = f.colour(x, y);
        o[x] = cv::Vec3b(c.b, c.g, c.r);
      } else {
        const auto g = static_cast<std::uint8_t>(std::lround(std::clamp(f.intensity(x, y), 0.f, 1.f) * 255.f));
        o[x] = cv::Vec3b(g, g, g);
      }
    }
  }
  return out;
}

/// An intensity plane ([0, 1]) as CV_8UC1 grey, x 255 rounded to nearest and saturated (the
/// input of OpenCV's optical-flow methods, e.g. the DIS and Farneback peers).
inline cv::Mat intensity_to_mat8(const image<float>& intensity) {
  cv::Mat m;
  as_mat(intensity).convertTo(m, CV_8U, 255.0);
  return m;
}

/// An optical flow from OpenCV's layout, one CV_32FC2 Mat of (dx, dy) pixels per pixel (what
/// cv::DISOpticalFlow::calc, cv::calcOpticalFlowFarneback and cv::readOpticalFlow give).
/// Throws `invalid_argument` naming the type on any other Mat.
inline optical_flow_field optical_flow_from_mat(const cv::Mat& flow) {
  if (flow.type() != CV_32FC2 || flow.dims != 2)
    throw invalid_argument("optical_flow_from_mat: expected a 2-D CV_32FC2 flow, got " + detail::mat_description(flow));
  optical_flow_field of{image<float>(flow.cols, flow.rows), image<float>(flow.cols, flow.rows)};
  for (int y = 0; y < flow.rows; ++y) {
    const auto* r = flow.ptr<cv::Vec2f>(y);
    for (int x = 0; x < flow.cols; ++x) {
      of.u(x, y) = r[x][0];
      of.v(x, y) = r[x][1];
    }
  }
  return of;
}

/// The inverse of `optical_flow_from_mat`: CV_32FC2 (u, v).  Throws `invalid_argument` when
/// the two planes differ in size.
inline cv::Mat optical_flow_to_mat(const optical_flow_field& of) {
  if (!of.u.same_size(of.v))
    throw invalid_argument("optical_flow_to_mat: u is " + std::to_string(of.u.width()) + "x" +
                           std::to_string(of.u.height()) + " but v is " + std::to_string(of.v.width()) + "x" +
                           std::to_string(of.v.height()));
  cv::Mat m(of.u.height(), of.u.width(), CV_32FC2);
  for (int y = 0; y < m.rows; ++y) {
    auto* r = m.ptr<cv::Vec2f>(y);
    for (int x = 0; x < m.cols; ++x) r[x] = cv::Vec2f(of.u(x, y), of.v(x, y));
  }
  return m;
}

}  // namespace kintraj

#endif  // KINTRAJ_OPENCV_CONVERT_HPP
