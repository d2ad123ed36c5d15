#ifndef KINTRAJ_IO_DEVICE_BUFFERS_HPP
#define KINTRAJ_IO_DEVICE_BUFFERS_HPP

/// \file
/// Conversion of raw depth-camera buffers (OpenNI2 / Kinect style: 16-bit depth
/// in millimetres with 0 = no reading, RGB888 colour) into `rgbd_frame`s, and the
/// pinhole camera implied by a sensor's fields of view.  Kept apart from the
/// OpenNI2 adapter so it is tested without a device or the OpenNI2 SDK.

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"

namespace kintraj::io {

/// The pinhole camera of a `width x height` sensor with horizontal / vertical fields
/// of view `hfov_rad`, `vfov_rad`: f = (size / 2) / tan(fov / 2), principal point at
/// the image centre ((size - 1) / 2, pixel centres at integers).
inline pinhole_camera<double> camera_from_fov(double hfov_rad, double vfov_rad, int width, int height,
                                              double depth_scale = 1000) {
  if (!(hfov_rad > 0 && hfov_rad < M_PI && vfov_rad > 0 && vfov_rad < M_PI) || width <= 0 || height <= 0)
    throw invalid_argument("camera_from_fov: fields of view must be in (0, pi) and sizes > 0");
  return {0.5 * width / std::tan(0.5 * hfov_rad), 0.5 * height / std::tan(0.5 * vfov_rad), 0.5 * (width - 1),
          0.5 * (height - 1), depth_scale};
}

/// A frame from registered device buffers: `depth_mm` row-major `width x height`
/// millimetres (0 = no reading, converted to NaN; metres = mm / 1000 whatever the
/// camera's depth_scale, which only concerns files), `rgb888` row-major R, G, B
/// bytes of the same size, or empty for a depth-only device (intensity is then 0).
/// `row_bytes_*` are the buffers' strides (0 = tightly packed).
/// Throws `invalid_argument` on sizes that do not match the buffers.
inline rgbd_frame frame_from_device_buffers(std::span<const std::uint16_t> depth_mm, std::span<const std::uint8_t> rgb888,
                                            int width, int height, const pinhole_camera<double>& camera,
                                            double timestamp_s, std::size_t depth_row_bytes = 0,
                                            std::size_t rgb_row_bytes = 0) {
  camera.validate();
  if (width <= 0 || height <= 0) throw invalid_argument("frame_from_device_buffers: empty frame");
  const std::size_t dstride = depth_row_bytes ? depth_row_bytes / 2 : static_cast<std::size_t>(width);
  const std::size_t cstride = rgb_row_bytes ? rgb_row_bytes : 3 * static_cast<std::size_t>(width);
  if (dstride < static_cast<std::size_t>(width) || depth_mm.size() < dstride * (height - 1) + width)
    throw invalid_argument("frame_from_device_buffers: depth buffer of " + std::to_string(depth_mm.size()) +
                           " values is too small for " + std::to_string(width) + "x" + std::to_string(height));
  if (!rgb888.empty() && (cstride < 3 * static_cast<std::size_t>(width) || rgb888.size() < cstride * (height - 1) + 3 * width))
    throw invalid_argument("frame_from_device_buffers: colour buffer of " + std::to_string(rgb888.size()) +
                           " bytes is too small for " + std::to_string(width) + "x" + std::to_string(height) + " RGB888");
  rgbd_frame f;
  f.camera = camera;
  f.timestamp_s = timestamp_s;
  f.intensity = image<float>(width, height, 0.f);
  f.depth_m = image<float>(width, height);
  if (!rgb888.empty()) f.colour = image<rgb8>(width, height);
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < height; ++y) {
    const std::uint16_t* d = depth_mm.data() + dstride * y;
    for (int x = 0; x < width; ++x) f.depth_m(x, y) = d[x] == 0 ? nan : 1e-3f * static_cast<float>(d[x]);
    if (rgb888.empty()) continue;
    const std::uint8_t* c = rgb888.data() + cstride * y;
    for (int x = 0; x < width; ++x) {
      const rgb8 px{c[3 * x], c[3 * x + 1], c[3 * x + 2]};
      f.colour(x, y) = px;
      f.intensity(x, y) = (0.299f * px.r + 0.587f * px.g + 0.114f * px.b) / 255.f;
    }
  }
  return f;
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_DEVICE_BUFFERS_HPP
