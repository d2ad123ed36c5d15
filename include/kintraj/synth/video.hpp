#ifndef KINTRAJ_SYNTH_VIDEO_HPP
#define KINTRAJ_SYNTH_VIDEO_HPP

/// \file
/// `synth::video`: one rendered RGB-D gesture video (a person in front of a plain
/// wall, Kinect v1 camera and noise), with random access, streaming, and exact
/// ground truth: the scene flow of every frame pair and the 3-D path of each hand.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/frame_source.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/synth/body.hpp"
#include "kintraj/synth/gesture.hpp"
#include "kintraj/synth/noise.hpp"
#include "kintraj/synth/random.hpp"
#include "kintraj/synth/render.hpp"

namespace kintraj::synth {

/// Everything that defines one video.  Image size must have the Kinect's 4:3
/// aspect; the camera is kinect_v1_camera() scaled by width / 640.
struct sequence_spec {
  std::string name = "sequence";
  std::string subject = "s01";
  body_shape body;
  performance motion;
  staging stage;
  double wall_distance_m = 3.2;  ///< the plain wall z = wall_distance_m (camera frame)
  Eigen::Vector3f wall_colour{200.f, 196.f, 186.f};
  Eigen::Vector3f floor_colour{125.f, 112.f, 98.f};
  float wall_contrast = 0.03f;  ///< a plain wall: barely textured
  Eigen::Vector3d light = Eigen::Vector3d(-0.3, -0.6, -1.0).normalized();
  float gain = 1.f;  ///< exposure
  std::uint64_t room_seed = 1;
  kinect_v1_noise sensor;
  bool noisy = true;  ///< false: the noise-free rendering (exact depth in metres, no holes)
  int width = 320;
  int height = 240;
  double fps = 30.0;
  std::uint64_t noise_seed = 1;

  /// Throws `invalid_argument` on a bad size (not 4:3, < 16x12), fps <= 0, a wall
  /// not behind the person, or invalid body / motion / sensor parameters.
  void validate() const {
    if (width < 16 || height < 12 || width > 4096 || height > 3072 || width * 3 != height * 4)
      throw invalid_argument("sequence_spec: size must be 4:3, at least 16x12 and at most 4096x3072, got " +
                             std::to_string(width) + "x" + std::to_string(height));
    if (!(fps > 0 && fps <= 1000)) throw invalid_argument("sequence_spec: fps must lie in (0, 1000]");
    if (!(stage.distance_m > 0.3)) throw invalid_argument("sequence_spec: the person must stand > 0.3 m from the camera");
    if (!(wall_distance_m > stage.distance_m + 0.3))
      throw invalid_argument("sequence_spec: the wall must be > 0.3 m behind the person");
    body.validate();
    motion.validate();
    sensor.validate();
  }
  pinhole_camera<double> camera() const { return kinect_v1_camera<double>().scaled(width / 640.0); }
  /// Number of frames: round(duration * fps), at least 2.
  int frame_count() const { return std::max(2, static_cast<int>(std::lround(motion.duration_s() * fps))); }
};

/// One rendered video.  Frame i shows the scene at time i / fps.  The video is
/// deterministic: frame(i) depends only on the spec and i (not on the order of
/// calls or on the number of OpenMP threads).
///
/// Streaming: a `kintraj::SizedFrameSource` (`next()` yields frames 0, 1, ... then
/// nullopt; `size()` frames), also `next(f)` filling a frame in place, random access
/// `frame(i)`, and `rewind()` to start again.
class video {
 public:
  /// Index of the wall and of the floor in scene::parts (after the body's primitives).
  static constexpr int wall_part = body_part_count;
  static constexpr int floor_part = body_part_count + 1;

  explicit video(sequence_spec spec) : spec_(std::move(spec)) {
    spec_.validate();
    camera_ = spec_.camera();
    looks_ = body_looks(spec_.body);
    looks_.push_back(make_appearance(spec_.wall_colour, spec_.wall_contrast, 0.08, mix({spec_.room_seed, 1})));
    looks_.push_back(make_appearance(spec_.floor_colour, 0.25f, 0.05, mix({spec_.room_seed, 2})));
    is_static_.assign(body_part_count + 2, false);
    is_static_[wall_part] = is_static_[floor_part] = true;
    // The static room rendered once: every frame starts from it.
    render(scene_at(0), camera_, spec_.width, spec_.height, background_, nullptr, &is_static_);
    for (int y = 0; y < background_.height(); ++y)
      for (int x = 0; x < background_.width(); ++x)
        if (background_.part(x, y) >= 0 && background_.part(x, y) < body_part_count)
          throw error("video: internal error, a body part in the background render");
  }

  const sequence_spec& spec() const noexcept { return spec_; }
  const pinhole_camera<double>& camera() const noexcept { return camera_; }
  int size() const noexcept { return spec_.frame_count(); }
  int width() const noexcept { return spec_.width; }
  int height() const noexcept { return spec_.height; }
  double time_s(int i) const noexcept { return i / spec_.fps; }

  /// The posed body at frame i.
  body_pose pose(int i) const { return pose_at(spec_.body, spec_.motion, spec_.stage, time_s(i)); }

  /// The full scene at frame i: the body's primitives, then the wall and the floor.
  scene scene_at(int i) const {
    scene s;
    s.parts = body_primitives(spec_.body, pose(i), 0);
    primitive wall;
    wall.kind = shape_kind::plane;
    wall.t = Eigen::Vector3d(0, 0, spec_.wall_distance_m);
    wall.look = static_cast<int>(looks_.size()) - 2;
    primitive floor;
    floor.kind = shape_kind::plane;
    floor.R << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // local z = 0 is the camera plane y = camera_height
    floor.t = Eigen::Vector3d(0, spec_.stage.camera_height_m, 0);
    floor.look = static_cast<int>(looks_.size()) - 1;
    s.parts.push_back(wall);
    s.parts.push_back(floor);
    s.looks = looks_;
    s.light = spec_.light.normalized();
    s.gain = spec_.gain;
    return s;
  }

  /// The noise-free render of frame i (depth, colour, and which surface point each pixel sees).
  void render_clean(int i, render_buffers& out) const {
    check(i);
    render(scene_at(i), camera_, spec_.width, spec_.height, out, &background_, &is_static_);
  }

  /// Frame i as the sensor delivers it (with `spec().noisy`, depth rounded to
  /// 1 / depth_scale units as the 16-bit files hold it); `clean` receives the
  /// noise-free render.
  rgbd_frame frame(int i, render_buffers& clean) const {
    render_clean(i, clean);
    rgbd_frame f;
    f.camera = camera_;
    f.timestamp_s = time_s(i);
    const std::uint64_t key = mix({spec_.noise_seed, static_cast<std::uint64_t>(i)});
    f.depth_m = clone(clean.depth);
    kinect_v1_noise quiet = spec_.sensor;
    if (spec_.noisy) {
      apply_depth_noise(spec_.sensor, f.depth_m, clean.cos_incidence, camera_, key);
      const double s = camera_.depth_scale;
      for (float& z : f.depth_m.pixels())
        if (!std::isnan(z)) z = static_cast<float>(std::round(z * s) / s);
    } else {
      quiet.colour_sigma = 0;
    }
    apply_colour_noise(quiet, clean.r, clean.g, clean.b, f.colour, key);
    f.intensity = image<float>(spec_.width, spec_.height);
    for (int y = 0; y < spec_.height; ++y)
      for (int x = 0; x < spec_.width; ++x) {
        const rgb8 c = f.colour(x, y);
        f.intensity(x, y) = (0.299f * c.r + 0.587f * c.g + 0.114f * c.b) / 255.f;
      }
    return f;
  }
  rgbd_frame frame(int i) const {
    render_buffers clean;
    return frame(i, clean);
  }

  /// Ground-truth scene flow from frame i to i + 1: for the surface point seen at
  /// each pixel of frame i, with coordinates p in its primitive's frame,
  ///   v = (R_{i+1} p + t_{i+1}) - (R_i p + t_i)   (metres per frame, camera frame),
  /// zero on the wall and floor, NaN where frame i has no depth (`frame_i.depth_m`).
  /// `clean_i` is the noise-free render of frame i.
  scene_flow_field scene_flow(int i, const render_buffers& clean_i, const rgbd_frame& frame_i) const {
    check(i);
    check(i + 1);
    const scene a = scene_at(i), b = scene_at(i + 1);
    scene_flow_field f(spec_.width, spec_.height);
    for (int y = 0; y < spec_.height; ++y)
      for (int x = 0; x < spec_.width; ++x) {
        const int k = clean_i.part(x, y);
        if (k < 0 || std::isnan(frame_i.depth_m(x, y))) continue;
        const Eigen::Vector3d p = clean_i.local(x, y).cast<double>();
        const auto& pa = a.parts[static_cast<std::size_t>(k)];
        const auto& pb = b.parts[static_cast<std::size_t>(k)];
        f.set(x, y, (pb.to_camera(p) - pa.to_camera(p)).cast<float>());
      }
    return f;
  }
  scene_flow_field scene_flow(int i) const {
    render_buffers clean;
    const rgbd_frame f = frame(i, clean);
    return scene_flow(i, clean, f);
  }

  /// The 3-D path of each hand's centre (camera frame) over all frames, with its
  /// pixel: id 0 the right hand, id 1 the left hand, start_frame 0.
  std::vector<trajectory> hand_paths() const {
    std::vector<trajectory> out(2);
    for (const side s : {side::right, side::left}) {
      trajectory& t = out[static_cast<std::size_t>(s)];
      t.id = static_cast<int>(s);
      for (int i = 0; i < size(); ++i) {
        const body_pose p = pose(i);
        const Eigen::Vector3d X = p.R * hand_centre_body(spec_.body, p.arm(s)) + p.t;
        t.points.push_back(X);
        t.pixels.push_back(camera_.project(X).cast<float>());
      }
    }
    return out;
  }

  /// The next frame of the stream into `f`; false (f untouched) after the last.
  bool next(rgbd_frame& f) {
    if (cursor_ >= size()) return false;
    f = frame(cursor_++);
    return true;
  }
  /// The next frame of the stream, or nullopt after the last (kintraj::FrameSource).
  std::optional<rgbd_frame> next() {
    if (cursor_ >= size()) return std::nullopt;
    return frame(cursor_++);
  }
  /// Index of the frame `next` returns next.
  int position() const noexcept { return cursor_; }
  void rewind() noexcept { cursor_ = 0; }

 private:
  void check(int i) const {
    if (i < 0 || i >= size())
      throw invalid_argument("video '" + spec_.name + "': frame " + std::to_string(i) + " outside [0, " +
                             std::to_string(size()) + ")");
  }

  sequence_spec spec_;
  pinhole_camera<double> camera_;
  std::vector<appearance> looks_;
  std::vector<bool> is_static_;
  render_buffers background_;
  int cursor_ = 0;
};

static_assert(kintraj::SizedFrameSource<video>);

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_VIDEO_HPP
