#ifndef KINTRAJ_OPENCV_FLOW_COLOUR_HPP
#define KINTRAJ_OPENCV_FLOW_COLOUR_HPP

/// \file
/// Pictures of flow fields: the Middlebury colour-wheel coding of image-plane flow
/// (Baker et al., IJCV 2011) and the scene-flow figure (vx, vy, vz as grey maps side by side,
/// as Quiroga et al. 2013 Fig. 1, plus the colour-coded image-plane flow, titled, with their
/// scales).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>

#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/detail/figure_text.hpp"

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

/// The 99th percentile of |vx|, |vy|, |vz| over the finite values, metres per frame (the grey
/// scale of `scene_flow_maps`); 1 when there are none or all are 0.
inline float scene_flow_display_max(const scene_flow_field& sf) {
  std::vector<float> mags;
  for (const image<float>* p : {&sf.vx, &sf.vy, &sf.vz})
    for (int y = 0; y < sf.height(); ++y)
      for (int x = 0; x < sf.width(); ++x)
        if (std::isfinite((*p)(x, y))) mags.push_back(std::abs((*p)(x, y)));
  const float m = detail::robust_max(std::move(mags));
  return m > 0 ? m : 1.f;
}

/// The 99th percentile of the image-plane flow's magnitude, pixels (the colour scale of
/// `flow_to_colour`); 1 when there is none.
inline float optical_flow_display_max(const optical_flow_field& of) {
  std::vector<float> mags;
  for (int y = 0; y < of.u.height(); ++y)
    for (int x = 0; x < of.u.width(); ++x)
      if (std::isfinite(of.u(x, y)) && std::isfinite(of.v(x, y))) mags.push_back(std::hypot(of.u(x, y), of.v(x, y)));
  const float m = detail::robust_max(std::move(mags));
  return m > 0 ? m : 1.f;
}

/// One image of width 4W, no text: vx, vy, vz as grey maps (mid grey = 0, black / white = -/+
/// `scene_flow_display_max`, shared by the three; beyond it they clip) and the colour-coded
/// image-plane flow.  NaN (no estimate) is drawn dark blue in the grey maps and black in the
/// colour map.
inline cv::Mat scene_flow_maps(const scene_flow_field& sf, const optical_flow_field& of) {
  const int w = sf.width(), h = sf.height();
  const image<float>* planes[3] = {&sf.vx, &sf.vy, &sf.vz};
  const float m = scene_flow_display_max(sf);
  cv::Mat out(h, 4 * w, CV_8UC3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float v = (*planes[c])(x, y);
        out.at<cv::Vec3b>(y, c * w + x) =
            std::isfinite(v) ? cv::Vec3b::all(static_cast<std::uint8_t>(std::lround(127.5f + 127.5f * std::clamp(v / m, -1.f, 1.f))))
                             : cv::Vec3b(96, 0, 0);
      }
  flow_to_colour(of, optical_flow_display_max(of)).copyTo(out(cv::Rect(3 * w, 0, w, h)));
  return out;
}

/// The scene-flow figure (as Quiroga et al. 2013 Fig. 1): `scene_flow_maps` with a title over
/// each panel ("vx, mm/frame", ..., "image flow, px"), and under them the grey scale of the
/// three components (-M, 0, +M mm/frame) and the flow colour wheel (the colour of each
/// direction, saturated at the printed radius in pixels).  The text is scaled to the frame
/// size and never cut off (`texts`, when given, receives every text box).
inline cv::Mat scene_flow_panel(const scene_flow_field& sf, const optical_flow_field& of, detail::text_log* texts = nullptr) {
  const int w = sf.width(), h = sf.height();
  const cv::Mat maps = scene_flow_maps(sf, of);
  const double fs = std::clamp(h / 320.0, 0.33, 0.6);  // font scale: ~9 px text at 120 rows, ~16 px at 480
  int baseline = 0;
  const int text_h = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, fs, 1, &baseline).height + baseline;
  const int title_h = text_h + 8, bar_h = std::max(6, text_h), legend_h = std::max(bar_h + text_h + 12, std::min(w, 2 * text_h + 16));
  cv::Mat out(title_h + h + legend_h, 4 * w, CV_8UC3, cv::Scalar(255, 255, 255));
  maps.copyTo(out(cv::Rect(0, title_h, 4 * w, h)));
  const cv::Scalar black(0, 0, 0);
  const char* titles[4] = {"vx, mm/frame", "vy, mm/frame", "vz, mm/frame", "image flow, px"};
  for (int c = 0; c < 4; ++c) {
    cv::Mat strip = out(cv::Rect(c * w, 0, w, title_h));
    detail::put_text_fitted(strip, titles[c], {4, title_h - 4 - baseline}, fs, black, texts, w - 8);
  }
  // The grey scale under the three component maps: -M .. +M mm/frame.
  const float m_mm = 1000.f * scene_flow_display_max(sf);
  cv::Mat legend = out(cv::Rect(0, title_h + h, 3 * w, legend_h));
  const int x0 = 8, x1 = 3 * w - 8, y0 = 4;
  for (int x = x0; x <= x1; ++x) {
    const double t = double(x - x0) / std::max(1, x1 - x0);
    cv::line(legend, {x, y0}, {x, y0 + bar_h}, cv::Scalar::all(std::lround(255 * t)));
  }
  cv::rectangle(legend, {x0, y0}, {x1, y0 + bar_h}, cv::Scalar(120, 120, 120), 1);
  char lo[32], hi[32];
  std::snprintf(lo, sizeof lo, "-%.3g", m_mm);
  std::snprintf(hi, sizeof hi, "+%.3g mm/frame", m_mm);
  const int ty = y0 + bar_h + text_h + 2;
  const int quarter = (x1 - x0) / 3;
  detail::put_text_fitted(legend, lo, {x0, ty}, fs, black, texts, quarter);
  const int zero_w = cv::getTextSize("0", cv::FONT_HERSHEY_SIMPLEX, fs, 1, nullptr).width;
  detail::put_text_fitted(legend, "0", {(x0 + x1 - zero_w) / 2, ty}, fs, black, texts, quarter);
  const int hi_w = std::min(quarter, cv::getTextSize(hi, cv::FONT_HERSHEY_SIMPLEX, fs, 1, nullptr).width);
  detail::put_text_fitted(legend, hi, {x1 - hi_w, ty}, fs, black, texts, quarter);
  // The colour wheel under the image flow: the colour of each direction of motion.
  cv::Mat wheel_strip = out(cv::Rect(3 * w, title_h + h, w, legend_h));
  const int r = std::max(3, std::min(legend_h / 2 - 3, w / 4));
  const cv::Point c(r + 6, legend_h / 2);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= r * r) wheel_strip.at<cv::Vec3b>(c.y + dy, c.x + dx) = flow_colour(float(dx), float(dy), float(r));
  char radius[48];
  std::snprintf(radius, sizeof radius, "%.3g px", optical_flow_display_max(of));
  detail::put_text_fitted(wheel_strip, radius, {c.x + r + 6, c.y + text_h / 2}, fs, black, texts, w - (c.x + r + 10));
  return out;
}

}  // namespace kintraj

#endif  // KINTRAJ_OPENCV_FLOW_COLOUR_HPP
