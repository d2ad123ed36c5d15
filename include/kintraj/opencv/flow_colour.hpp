#ifndef KINTRAJ_OPENCV_FLOW_COLOUR_HPP
#define KINTRAJ_OPENCV_FLOW_COLOUR_HPP

/// \file
/// Pictures of flow fields: the Middlebury colour-wheel coding of image-plane flow
/// (Baker et al., IJCV 2011) and the scene-flow panel (vx, vy, vz as grey maps side by side,
/// as Quiroga et al. 2013 Fig. 1, plus the colour-coded image-plane flow).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "kintraj/core/scene_flow_field.hpp"

namespace kintraj {

namespace detail {
/// The 99th percentile of the finite values (a display range that a few outliers cannot set); 0 if none.
inline float robust_max(std::vector<float> v) {
  if (v.empty()) return 0.f;
  const auto k = static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

/// The 55 colours of the Middlebury wheel: red -> yellow (15 steps), yellow -> green (6),
/// green -> cyan (4), cyan -> blue (11), blue -> magenta (13), magenta -> red (6); RGB.
inline const std::array<cv::Vec3f, 55>& colour_wheel() {
  static const std::array<cv::Vec3f, 55> wheel = [] {
    std::array<cv::Vec3f, 55> w{};
    int k = 0;
    const int n[6] = {15, 6, 4, 11, 13, 6};
    for (int i = 0; i < n[0]; ++i) w[k++] = {255.f, 255.f * i / n[0], 0.f};
    for (int i = 0; i < n[1]; ++i) w[k++] = {255.f - 255.f * i / n[1], 255.f, 0.f};
    for (int i = 0; i < n[2]; ++i) w[k++] = {0.f, 255.f, 255.f * i / n[2]};
    for (int i = 0; i < n[3]; ++i) w[k++] = {0.f, 255.f - 255.f * i / n[3], 255.f};
    for (int i = 0; i < n[4]; ++i) w[k++] = {255.f * i / n[4], 0.f, 255.f};
    for (int i = 0; i < n[5]; ++i) w[k++] = {255.f, 0.f, 255.f - 255.f * i / n[5]};
    return w;
  }();
  return wheel;
}
}  // namespace detail

/// The Middlebury colour of the flow (u, v) normalised by `max_radius` (pixels): hue = direction
/// (atan2(-v, -u), as the Middlebury code), saturation = |(u, v)| / max_radius (white = no motion),
/// colours beyond max_radius darkened.  Returned as OpenCV B, G, R.
inline cv::Vec3b flow_colour(float u, float v, float max_radius) {
  if (std::isnan(u) || std::isnan(v) || !(max_radius > 0)) return {0, 0, 0};
  const auto& wheel = detail::colour_wheel();
  const float fu = u / max_radius, fv = v / max_radius;
  const float rad = std::sqrt(fu * fu + fv * fv);
  const float a = std::atan2(-fv, -fu) / 3.14159265f;  // in [-1, 1]
  const float fk = (a + 1.f) / 2.f * static_cast<float>(wheel.size() - 1);
  const int k0 = static_cast<int>(fk), k1 = (k0 + 1) % static_cast<int>(wheel.size());
  const float f = fk - static_cast<float>(k0);
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) {
    float col = ((1 - f) * wheel[static_cast<std::size_t>(k0)][c] + f * wheel[static_cast<std::size_t>(k1)][c]) / 255.f;
    col = rad <= 1 ? 1 - rad * (1 - col) : col * 0.75f;
    out[2 - c] = static_cast<std::uint8_t>(std::lround(255.f * std::clamp(col, 0.f, 1.f)));
  }
  return out;
}

/// The colour-coded flow image (CV_8UC3, B, G, R); black where the flow is NaN.
/// `max_radius` <= 0 picks the 99th percentile of the flow magnitudes (so a few outliers do
/// not wash the picture out).
inline cv::Mat flow_to_colour(const optical_flow_field& of, float max_radius = 0.f) {
  const int w = of.u.width(), h = of.u.height();
  if (!(max_radius > 0)) {
    std::vector<float> mags;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (std::isfinite(of.u(x, y)) && std::isfinite(of.v(x, y))) mags.push_back(std::hypot(of.u(x, y), of.v(x, y)));
    max_radius = detail::robust_max(std::move(mags));
    if (!(max_radius > 0)) max_radius = 1.f;
  }
  cv::Mat out(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at<cv::Vec3b>(y, x) = flow_colour(of.u(x, y), of.v(x, y), max_radius);
  return out;
}

/// One image of width 4W: vx, vy, vz as grey maps (mid grey = 0, black / white = -/+ the 99th
/// percentile of |component| over the three, so they share one scale; beyond it they clip) and
/// the colour-coded image-plane flow.  NaN (no estimate) is drawn dark blue in the grey maps and
/// black in the colour map.
inline cv::Mat scene_flow_panel(const scene_flow_field& sf, const optical_flow_field& of) {
  const int w = sf.width(), h = sf.height();
  const image<float>* planes[3] = {&sf.vx, &sf.vy, &sf.vz};
  std::vector<float> mags;
  for (const auto* p : planes)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (std::isfinite((*p)(x, y))) mags.push_back(std::abs((*p)(x, y)));
  float m = detail::robust_max(std::move(mags));
  if (!(m > 0)) m = 1.f;
  cv::Mat out(h, 4 * w, CV_8UC3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float v = (*planes[c])(x, y);
        out.at<cv::Vec3b>(y, c * w + x) =
            std::isfinite(v) ? cv::Vec3b::all(static_cast<std::uint8_t>(std::lround(127.5f + 127.5f * std::clamp(v / m, -1.f, 1.f))))
                             : cv::Vec3b(96, 0, 0);
      }
  flow_to_colour(of).copyTo(out(cv::Rect(3 * w, 0, w, h)));
  return out;
}

}  // namespace kintraj

#endif  // KINTRAJ_OPENCV_FLOW_COLOUR_HPP
