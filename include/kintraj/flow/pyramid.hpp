#ifndef KINTRAJ_FLOW_PYRAMID_HPP
#define KINTRAJ_FLOW_PYRAMID_HPP

/// \file
/// Image and depth pyramids for the coarse-to-fine solver; depth downsampling keeps
/// NaN = missing (a coarse pixel has depth only where enough fine pixels have).  The same
/// resampling shrinks a whole frame (`downscale`, `limited_size`) for callers that work below
/// the sensor's resolution (pipeline::video_tracking_params::max_width).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/detail/openmp.hpp"
#include "kintraj/opencv/convert.hpp"

namespace kintraj::flow {

/// One pyramid level of a frame pair, everything a data term may read.
/// Intensities in [0, 1], depths in metres (NaN = missing), derivatives per level pixel.
/// Level pixel (x, y) covers full-resolution (x + 0.5) / scale_x - 0.5 (likewise y).
struct level_data {
  int level = 0;        ///< 0 = full resolution
  float scale_x = 1.f;  ///< level width / full width
  float scale_y = 1.f;  ///< level height / full height
  pinhole_camera<float> camera;  ///< the camera of this level's pixels
  image<float> I1, Z1;           ///< frame t: intensity, depth
  image<float> I2, Z2;           ///< frame t+1: intensity, depth
  image<float> I2x, I2y;         ///< d I_{t+1} / d(x, y), 5-point stencil (-1 8 0 -8 1) / 12
  image<float> Z2x, Z2y;         ///< d Z_{t+1} / d(x, y), central differences; NaN near missing depth

  int width() const noexcept { return I1.width(); }
  int height() const noexcept { return I1.height(); }
};

/// Pyramid geometry: how many levels and how they shrink.
struct pyramid_parameters {
  int max_levels = 5;          ///< levels including full resolution (>= 1)
  float scale_factor = 0.5f;   ///< size ratio between consecutive levels, in (0.3, 0.95]
  int min_width = 20;          ///< no level narrower (or lower) than this, pixels
  float presmooth_sigma = 0.f; ///< Gaussian sigma on the full-resolution intensities, pixels (0 = none)
  /// Border derivatives that never weigh their own pixel (0 on the border row and column):
  /// unbiased under noise (see detail::derivative_5pt).  false: replicated / one-sided border
  /// stencils, biased inwards under noise; kept by the `fast` preset (docs/scene_flow.md, "Image borders").
  bool unbiased_borders = true;
};

namespace detail {

/// NaN-aware area downsampling of a depth map: the mean of the measured fine depths
/// under each coarse pixel, NaN where fewer than half of them are measured.
inline image<float> downsample_depth(const image<float>& Z, int w, int h) {
  cv::Mat z(Z.height(), Z.width(), CV_32F), m(Z.height(), Z.width(), CV_32F);
  for (int y = 0; y < Z.height(); ++y) {
    const float* src = Z.row(y);
    float* zd = z.ptr<float>(y);
    float* md = m.ptr<float>(y);
    for (int x = 0; x < Z.width(); ++x) {
      const bool ok = !std::isnan(src[x]);
      zd[x] = ok ? src[x] : 0.f;
      md[x] = ok ? 1.f : 0.f;
    }
  }
  cv::Mat zs, ms;
  cv::resize(z, zs, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  cv::resize(m, ms, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  image<float> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float c = ms.at<float>(y, x);
      out(x, y) = c >= 0.5f ? zs.at<float>(y, x) / c : std::numeric_limits<float>::quiet_NaN();
    }
  return out;
}

inline image<float> downsample_intensity(const image<float>& I, int w, int h) {
  image<float> out(w, h);
  cv::Mat dst = as_mat(out);
  cv::resize(as_mat(I), dst, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  return out;
}

// Both derivative planes below use stencils that never weigh the pixel they are centred on,
// also at the image border: the stencil shrinks to the central difference one pixel from the
// border and to 0 on it (the derivative of the image reflected about its border row, OpenCV's
// BORDER_REFLECT_101).  A replicated or one-sided border stencil weighs its own pixel, so under
// sensor noise the gradient d I_{t+1} correlates with the residual I_{t+1}(x) - I_t(x) there, and
// the linearised data terms of a static scene push the flow into the image (measured on the
// renderer's static wall at 2x Kinect noise, fast preset: 0.31 px/frame at the border column,
// decaying over ~40 px; docs/scene_flow.md, "Image borders").

/// The 5-point derivative (v(i-2) - 8 v(i-1) + 8 v(i+1) - v(i+2)) / 12 at index i of a line of
/// n samples `at(j)`; within two samples of an end either the samples are replicated
/// (`unbiased_borders` false) or the stencil shrinks to the central difference one sample in
/// and to 0 on the end.
template <class At>
float stencil_5pt(int i, int n, bool unbiased_borders, const At& at) {
  const int k = std::min({2, i, n - 1 - i});
  if (k == 2 || !unbiased_borders) {
    const auto c = [n](int j) { return std::clamp(j, 0, n - 1); };
    return (at(c(i - 2)) - 8 * at(c(i - 1)) + 8 * at(c(i + 1)) - at(c(i + 2))) * (1.f / 12.f);
  }
  return k == 1 ? (at(i + 1) - at(i - 1)) * 0.5f : 0.f;
}

/// The central difference (v(i+1) - v(i-1)) / 2 at index i of a line of n samples; on an end
/// 0 (`unbiased_borders`) or the one-sided difference.
template <class At>
float stencil_central(int i, int n, bool unbiased_borders, const At& at) {
  if (i > 0 && i < n - 1) return (at(i + 1) - at(i - 1)) * 0.5f;
  if (unbiased_borders || n < 2) return 0.f;
  return i == 0 ? at(1) - at(0) : at(n - 1) - at(n - 2);
}

/// d/dx and d/dy with `stencil_5pt`: (I(x-2) - 8 I(x-1) + 8 I(x+1) - I(x+2)) / 12;
/// (I(x+1) - I(x-1)) / 2 one pixel from the border, 0 on it.  With `unbiased_borders` false:
/// the 5-point stencil everywhere on the image with its border replicated.
inline void derivative_5pt(const image<float>& I, image<float>& dx, image<float>& dy, bool unbiased_borders = true) {
  const int w = I.width(), h = I.height();
  dx = image<float>(w, h);
  dy = image<float>(w, h);
  KINTRAJ_OMP_PARALLEL_FOR_IF(static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels_light)
  for (int y = 0; y < h; ++y) {
    const float* r = I.row(y);
    float* ox = dx.row(y);
    float* oy = dy.row(y);
    const auto row = [r](int j) { return r[j]; };
    for (int x = 0; x < w; ++x)  // the whole stencil inside the row: no index clamping
      ox[x] = x >= 2 && x < w - 2 ? (r[x - 2] - 8 * r[x - 1] + 8 * r[x + 1] - r[x + 2]) * (1.f / 12.f)
                                  : stencil_5pt(x, w, unbiased_borders, row);
    if (y >= 2 && y < h - 2) {
      const float *m2 = I.row(y - 2), *m1 = I.row(y - 1), *p1 = I.row(y + 1), *p2 = I.row(y + 2);
      for (int x = 0; x < w; ++x) oy[x] = (m2[x] - 8 * m1[x] + 8 * p1[x] - p2[x]) * (1.f / 12.f);
    } else {
      for (int x = 0; x < w; ++x) oy[x] = stencil_5pt(y, h, unbiased_borders, [&I, x](int j) { return I(x, j); });
    }
  }
}

/// `stencil_central` differences (Z(x+1) - Z(x-1)) / 2, 0 on the border; a missing neighbour
/// (NaN) propagates.  With `unbiased_borders` false: one-sided differences on the border.
inline void derivative_central(const image<float>& Z, image<float>& dx, image<float>& dy, bool unbiased_borders = true) {
  const int w = Z.width(), h = Z.height();
  dx = image<float>(w, h);
  dy = image<float>(w, h);
  KINTRAJ_OMP_PARALLEL_FOR_IF(static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels_light)
  for (int y = 0; y < h; ++y) {
    const float* r = Z.row(y);
    float* ox = dx.row(y);
    float* oy = dy.row(y);
    const auto row = [r](int j) { return r[j]; };
    for (int x = 0; x < w; ++x) ox[x] = x > 0 && x < w - 1 ? (r[x + 1] - r[x - 1]) * 0.5f : stencil_central(x, w, unbiased_borders, row);
    if (y > 0 && y < h - 1) {
      const float *u = Z.row(y - 1), *d = Z.row(y + 1);
      for (int x = 0; x < w; ++x) oy[x] = (d[x] - u[x]) * 0.5f;
    } else {
      for (int x = 0; x < w; ++x) oy[x] = stencil_central(y, h, unbiased_borders, [&Z, x](int j) { return Z(x, j); });
    }
  }
}

/// The derivative planes of a level whose four planes are set.
inline void finish_level(level_data& L, bool unbiased_borders = true) {
  derivative_5pt(L.I2, L.I2x, L.I2y, unbiased_borders);
  derivative_central(L.Z2, L.Z2x, L.Z2y, unbiased_borders);
}

}  // namespace detail

/// Builds the pyramid of a frame pair, finest level first (`result[0]` is full resolution).
/// Level k has size round(W s^k) x round(H s^k) with s = `scale_factor`; levels stop before
/// one would be smaller than `min_width` in either direction.
/// Preconditions (throws `invalid_argument`): same sizes, non-empty, valid parameters.
/// The four chains (I and Z of each frame, the derivatives with frame t+1's) are
/// independent: with OpenMP they run as four jobs on the available threads.
inline std::vector<level_data> build_pyramid(const rgbd_frame& t, const rgbd_frame& t1, const pyramid_parameters& p) {
  if (t.intensity.empty() || !t.intensity.same_size(t1.intensity) || !t.depth_m.same_size(t.intensity) ||
      !t1.depth_m.same_size(t1.intensity))
    throw invalid_argument("build_pyramid: frames must be non-empty and of one size");
  if (!(p.max_levels >= 1 && p.scale_factor > 0.3f && p.scale_factor <= 0.95f && p.min_width >= 4))
    throw invalid_argument("build_pyramid: bad pyramid parameters");
  const int W = t.width(), H = t.height();
  // Geometry first: sizes, scales and cameras of every level.
  std::vector<level_data> levels(1);
  std::vector<std::pair<int, int>> sizes{{W, H}};
  levels[0].camera = t.camera.cast<float>();
  for (int k = 1; k < p.max_levels; ++k) {
    const double s = std::pow(static_cast<double>(p.scale_factor), k);
    const int w = static_cast<int>(std::lround(W * s)), h = static_cast<int>(std::lround(H * s));
    if (w < p.min_width || h < p.min_width) break;
    level_data L;
    L.level = k;
    L.scale_x = static_cast<float>(w) / static_cast<float>(W);
    L.scale_y = static_cast<float>(h) / static_cast<float>(H);
    L.camera = t.camera.scaled(L.scale_x, L.scale_y).cast<float>();
    levels.push_back(std::move(L));
    sizes.emplace_back(w, h);
  }
  // One plane's chain down the levels, each level from the one above.
  const auto intensity_chain = [&](const image<float>& I0, image<float> level_data::*plane) {
    if (p.presmooth_sigma > 0) {
      image<float> out(W, H);
      cv::Mat d = as_mat(out);
      cv::GaussianBlur(as_mat(I0), d, cv::Size(0, 0), p.presmooth_sigma);
      levels[0].*plane = std::move(out);
    } else {
      levels[0].*plane = clone(I0);
    }
    for (std::size_t k = 1; k < levels.size(); ++k) {
      const auto [w, h] = sizes[k];
      levels[k].*plane = detail::downsample_intensity(levels[k - 1].*plane, w, h);
    }
  };
  const auto depth_chain = [&](const image<float>& Z0, image<float> level_data::*plane) {
    levels[0].*plane = clone(Z0);
    for (std::size_t k = 1; k < levels.size(); ++k) {
      const auto [w, h] = sizes[k];
      levels[k].*plane = detail::downsample_depth(levels[k - 1].*plane, w, h);
    }
  };
  const auto job = [&](int j) {
    switch (j) {
      case 0:
        depth_chain(t1.depth_m, &level_data::Z2);
        for (auto& L : levels) detail::derivative_central(L.Z2, L.Z2x, L.Z2y, p.unbiased_borders);
        break;
      case 1:
        intensity_chain(t1.intensity, &level_data::I2);
        for (auto& L : levels) detail::derivative_5pt(L.I2, L.I2x, L.I2y, p.unbiased_borders);
        break;
      case 2: depth_chain(t.depth_m, &level_data::Z1); break;
      default: intensity_chain(t.intensity, &level_data::I1); break;
    }
  };
  // Longest jobs first; a thread that finishes early takes the next one.
  kintraj::detail::parallel_jobs(4, static_cast<long>(W) * H >= kintraj::detail::omp_min_pixels_light, job);
  return levels;
}

/// A frame size: width and height in pixels.
struct frame_size {
  int width = 0;
  int height = 0;
  bool operator==(const frame_size&) const = default;
};

/// The size a `width x height` image is worked at when no wider than `max_width` may be
/// used: the image shrunk by the smallest integer factor f with width / f <= max_width,
/// (round(width / f), round(height / f)); the image's own size when `max_width` is 0 or
/// the image is no wider.  An integer factor makes every working pixel the mean of whole
/// f x f blocks (one noise reduction everywhere).  Throws `invalid_argument` on a negative
/// `max_width` or a size below 1.
inline frame_size limited_size(int width, int height, int max_width) {
  if (width < 1 || height < 1) throw invalid_argument("limited_size: the size must be at least 1x1");
  if (max_width < 0) throw invalid_argument("limited_size: max_width must be >= 0 (0 = no limit), got " + std::to_string(max_width));
  if (max_width == 0 || width <= max_width) return {width, height};
  const int f = (width + max_width - 1) / max_width;
  return {std::max(1, static_cast<int>(std::lround(double(width) / f))), std::max(1, static_cast<int>(std::lround(double(height) / f)))};
}

/// `f` area-resampled to `size`: intensity and colour by their mean (cv::INTER_AREA), depth by
/// the mean of its measured pixels (NaN where fewer than half are measured, as a pyramid level
/// has it), the camera of the new pixels (pixel centres kept: c' = (c + 0.5) s - 0.5 per axis),
/// the timestamp kept.  Meant for shrinking; throws `invalid_argument` on an empty frame or size.
inline rgbd_frame downscale(const rgbd_frame& f, frame_size size) {
  if (f.intensity.empty() || size.width < 1 || size.height < 1) throw invalid_argument("downscale: empty frame or size");
  if (!f.depth_m.same_size(f.intensity)) throw invalid_argument("downscale: the frame's intensity and depth differ in size");
  rgbd_frame out;
  out.intensity = detail::downsample_intensity(f.intensity, size.width, size.height);
  out.depth_m = detail::downsample_depth(f.depth_m, size.width, size.height);
  if (!f.colour.empty()) {
    out.colour = image<rgb8>(size.width, size.height);
    cv::Mat dst = as_mat(out.colour);
    cv::resize(as_mat(f.colour), dst, cv::Size(size.width, size.height), 0, 0, cv::INTER_AREA);
  }
  out.camera = f.camera.scaled(double(size.width) / f.width(), double(size.height) / f.height());
  out.timestamp_s = f.timestamp_s;
  return out;
}

/// `v` resampled to `size` for frames shrunk by `downscale`: each component the mean of the
/// estimates under a working pixel (metres per frame, so no rescaling), NaN where fewer than
/// half of them have one.  Throws `invalid_argument` on an empty field or size.
inline scene_flow_field downscale(const scene_flow_field& v, frame_size size) {
  if (v.empty() || size.width < 1 || size.height < 1) throw invalid_argument("downscale: empty flow or size");
  scene_flow_field out;
  out.vx = detail::downsample_depth(v.vx, size.width, size.height);  // the NaN-aware mean of depth
  out.vy = detail::downsample_depth(v.vy, size.width, size.height);
  out.vz = detail::downsample_depth(v.vz, size.width, size.height);
  return out;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_PYRAMID_HPP
