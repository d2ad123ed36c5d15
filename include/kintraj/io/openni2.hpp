#ifndef KINTRAJ_IO_OPENNI2_HPP
#define KINTRAJ_IO_OPENNI2_HPP

/// \file
/// Optional OpenNI2 capture adapter (Kinect v1, Asus Xtion, PrimeSense): a frame
/// source over a live device or an `.oni` recording.  Needs the OpenNI2 SDK
/// (`libopenni2-dev` on Debian: include <OpenNI.h> from /usr/include/openni2, link
/// libOpenNI2); built only when CMake finds it (KINTRAJ_WITH_OPENNI2).

#include <OpenNI.h>

#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/io/device_buffers.hpp"

namespace kintraj::io {

/// Thrown when no OpenNI2 device (or no readable .oni file) can be opened.
class device_not_found : public error {
 public:
  using error::error;
};

/// Frames from an OpenNI2 device or .oni file: 640x480 at 30 fps where the device
/// offers it, depth registered to colour when supported, mirroring off, depth in
/// millimetres converted to metres with 0 = missing (NaN), device timestamps (us)
/// kept as seconds.  `next()` waits at most `timeout_ms` for a frame and returns
/// nullopt at the end of a recording or when the device stops sending: it never
/// hangs.  Not copyable; one instance per device.
class openni2_source {
 public:
  /// Opens `uri`: empty = the first device, else an .oni path or a device URI.
  explicit openni2_source(const std::string& uri = {}, int timeout_ms = 2000) : timeout_ms_(timeout_ms) {
    if (openni::OpenNI::initialize() != openni::STATUS_OK)
      throw device_not_found(std::string("OpenNI2 initialisation failed: ") + openni::OpenNI::getExtendedError());
    try {
      open(uri);
    } catch (...) {
      release();
      throw;
    }
  }
  openni2_source(const openni2_source&) = delete;
  openni2_source& operator=(const openni2_source&) = delete;
  ~openni2_source() { release(); }

  /// The camera implied by the depth stream's fields of view (depth_scale 1000).
  const pinhole_camera<double>& camera() const noexcept { return camera_; }
  bool has_colour() const noexcept { return has_colour_; }

  /// The next frame, or nullopt at the end of a recording / after `timeout_ms` without data.
  std::optional<rgbd_frame> next() {
    openni::VideoStream* streams[] = {&depth_};
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, timeout_ms_) != openni::STATUS_OK) return std::nullopt;
    openni::VideoFrameRef d, c;
    if (depth_.readFrame(&d) != openni::STATUS_OK || !d.isValid()) return std::nullopt;
    if (d.getVideoMode().getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM)
      throw error("OpenNI2 depth stream is not in millimetres (PIXEL_FORMAT_DEPTH_1_MM)");
    const int w = d.getWidth(), h = d.getHeight();
    std::span<const std::uint8_t> rgb;
    std::size_t rgb_stride = 0;
    if (has_colour_) {
      openni::VideoStream* cs[] = {&colour_};
      if (openni::OpenNI::waitForAnyStream(cs, 1, &ready, timeout_ms_) == openni::STATUS_OK &&
          colour_.readFrame(&c) == openni::STATUS_OK && c.isValid() && c.getWidth() == w && c.getHeight() == h &&
          c.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_RGB888) {
        rgb = {static_cast<const std::uint8_t*>(c.getData()), static_cast<std::size_t>(c.getDataSize())};
        rgb_stride = static_cast<std::size_t>(c.getStrideInBytes());
      }
    }
    const std::span<const std::uint16_t> depth{static_cast<const std::uint16_t*>(d.getData()),
                                               static_cast<std::size_t>(d.getDataSize()) / 2};
    return frame_from_device_buffers(depth, rgb, w, h, camera_, 1e-6 * static_cast<double>(d.getTimestamp()),
                                     static_cast<std::size_t>(d.getStrideInBytes()), rgb_stride);
  }

 private:
  void release() noexcept {
    depth_.stop();
    colour_.stop();
    depth_.destroy();
    colour_.destroy();
    device_.close();
    openni::OpenNI::shutdown();
  }

  void open(const std::string& uri) {
    const char* target = uri.empty() ? openni::ANY_DEVICE : uri.c_str();
    if (device_.open(target) != openni::STATUS_OK)
      throw device_not_found(uri.empty() ? std::string("no OpenNI2 device found")
                                         : uri + ": cannot open (" + openni::OpenNI::getExtendedError() + ")");
    if (device_.isFile()) {
      if (auto* pc = device_.getPlaybackControl()) pc->setRepeatEnabled(false);
    }
    if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK)
      throw device_not_found("OpenNI2 device has no depth stream");
    if (!device_.isFile()) {
      openni::VideoMode m = depth_.getVideoMode();
      m.setResolution(640, 480);
      m.setFps(30);
      m.setPixelFormat(openni::PIXEL_FORMAT_DEPTH_1_MM);
      depth_.setVideoMode(m);
    }
    depth_.setMirroringEnabled(false);
    has_colour_ = device_.hasSensor(openni::SENSOR_COLOR) &&
                  colour_.create(device_, openni::SENSOR_COLOR) == openni::STATUS_OK;
    if (has_colour_) {
      if (!device_.isFile()) {
        openni::VideoMode m = colour_.getVideoMode();
        m.setResolution(640, 480);
        m.setFps(30);
        m.setPixelFormat(openni::PIXEL_FORMAT_RGB888);
        colour_.setVideoMode(m);
      }
      colour_.setMirroringEnabled(false);
      if (device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
        device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
      device_.setDepthColorSyncEnabled(true);
    }
    if (depth_.start() != openni::STATUS_OK) throw device_not_found("cannot start the OpenNI2 depth stream");
    if (has_colour_ && colour_.start() != openni::STATUS_OK) has_colour_ = false;
    const openni::VideoMode dm = depth_.getVideoMode();
    camera_ = camera_from_fov(depth_.getHorizontalFieldOfView(), depth_.getVerticalFieldOfView(), dm.getResolutionX(),
                              dm.getResolutionY());
  }

  openni::Device device_;
  openni::VideoStream depth_, colour_;
  bool has_colour_ = false;
  int timeout_ms_;
  pinhole_camera<double> camera_;
};

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_OPENNI2_HPP
