#ifndef KINTRAJ_PIPELINE_VIDEO_TRACKER_HPP
#define KINTRAJ_PIPELINE_VIDEO_TRACKER_HPP

/// \file
/// The one tracker configuration of the library and its streaming engine: the settings
/// (`video_tracking_params`, whose defaults are the defaults of every program: kintraj_track,
/// the gesture pipeline on sequences, online recognition) and `video_tracker`, which turns
/// RGB-D frames pushed one at a time into 3D+t trajectories (scene flow between consecutive
/// frames fed to the dense tracker, the seed paper's Sec. 2).  `track_video` (track_video.hpp)
/// runs it over a whole frame source; `online_recognizer` pushes a stream through it.

#include <cstddef>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/core/sensor_noise.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/flow/motion_region.hpp"
#include "kintraj/flow/pyramid.hpp"
#include "kintraj/flow/scene_flow_solver.hpp"
#include "kintraj/flow/solver_parameters.hpp"
#include "kintraj/track/concepts.hpp"
#include "kintraj/track/dense_tracker.hpp"
#include "kintraj/track/grid_sampling.hpp"
#include "kintraj/track/noise_aware_pruning.hpp"
#include "kintraj/track/seed_pixel_test.hpp"
#include "kintraj/track/trajectory_pruning.hpp"

namespace kintraj::pipeline {

/// Everything that decides the trajectories of a video (a plain aggregate).  Its defaults are
/// the library's one tracker default, shared by every program (README "Options"): the `fast`
/// flow (a fixed camera sees small inter-frame motions; docs/capture.md has the costs), a
/// 5-pixel grid, 15-step tracks, and the noise-aware static test (Kinect v1 noise calibrated
/// on the first two frames; docs/trajectories.md, docs/results.md), with 3 cm as the absolute
/// threshold of the spread test (`noise_aware = nullopt`), and frames wider than 320 pixels
/// tracked at a shrunk size (`max_width`).
struct video_tracking_params {
  flow::preset flow_preset = flow::preset::fast;  ///< the scene-flow solver's preset
  /// Start each solve from the previous pair's flow (sequences move smoothly); off by
  /// default; not combined with `static_camera`.
  bool warm_start = false;
  /// Fixed camera: solve only where the frames change, zero motion elsewhere
  /// (flow/motion_region.hpp).  Off (nullopt) by default; wrong for a moving camera.
  std::optional<flow::motion_region_params> static_camera;
  track::grid_sampling sampling{};
  /// Stop rules, length and erratic test; `min_spread_m` (metres) is the static test only
  /// when `noise_aware` is nullopt.  3 cm: above the Kinect's axial noise at 3 m (1.6 cm).
  track::trajectory_pruning pruning = default_pruning();
  /// The noise-aware static test (track/noise_aware_pruning.hpp) in place of
  /// `pruning.min_spread_m` (then unused); nullopt = the absolute threshold.  On by default.
  std::optional<track::noise_static_test> noise_aware = track::noise_static_test{};
  /// Multiply the noise models of `noise_aware` and of `static_camera->noise` by the scale
  /// `estimate_noise_scale` measures on the first two frames (a sensor noisier or quieter than
  /// the model; the frames must show a mostly static scene, as a fixed camera does).
  bool calibrate_noise = true;
  /// With `static_camera` only (ignored without it): a track is also static when its seed
  /// pixel sees the same surface over all its frames (track/seed_pixel_test.hpp): the static
  /// points that noisy flow drags along, which no test on the track's own path can tell from
  /// motion.  Its noise model is calibrated with the others.  On by default; nullopt = off.
  std::optional<track::seed_pixel_test> seed_test = track::seed_pixel_test{};
  track::dense_tracker_options tracker{};
  /// Frames wider than this are tracked shrunk by the smallest integer factor that brings them
  /// within it (flow::limited_size, flow::downscale: area means, NaN-aware depth, the camera
  /// scaled), 0 = at the input's size.  Every pixel setting (`sampling`, the static camera's
  /// region, the seed test's patch, the solver's pyramid) then applies to the shrunk frames;
  /// the trajectories' points are metric and their pixels are given in the input's pixels.
  /// 320: the size the pixel settings were chosen and measured at (the renderer's 320x240),
  /// so a 640x480 stream is tracked as a 320x240 one, at a quarter of the cost (online use at
  /// 30 fps; docs/capture.md).
  int max_width = 320;

  /// Whether the seed-pixel test is in use (`seed_test` with `static_camera`).
  bool uses_seed_test() const noexcept { return seed_test.has_value() && static_camera.has_value(); }

  /// The default `pruning`: `trajectory_pruning{}` with a 3 cm static threshold.
  static track::trajectory_pruning default_pruning() {
    track::trajectory_pruning p;
    p.min_spread_m = 0.03;
    return p;
  }

  /// Throws `invalid_argument` on a bad grid stride, pruning or noise test.
  void validate() const {
    if (sampling.stride_px < 1) throw invalid_argument("video_tracking_params: sampling.stride_px must be >= 1");
    if (max_width != 0 && max_width < 32)
      throw invalid_argument("video_tracking_params: max_width must be 0 (no limit) or at least 32 pixels, got " + std::to_string(max_width));
    pruning.validate();
    if (noise_aware) noise_aware->validate();
    if (static_camera && static_camera->noise) static_camera->noise->validate();
    if (seed_test) seed_test->validate();
  }

  /// One line of the settings the programs expose (their tracker options, README "Options"),
  /// for a setup line: "flow preset fast, track stride 5 px, track length 15 frames, static
  /// test noise (Kinect v1 noise model), static camera off, max width 320 px" ("max width
  /// off" for 0).  The spread test names its
  /// threshold (`min spread 0.03 m`); the static camera its region-noise and seed-test settings
  /// ("static camera on (region noise on, seed test on)").
  std::string describe() const {
    char b[320];
    char test[80];
    if (noise_aware) std::snprintf(test, sizeof test, "noise (Kinect v1 noise model%s)", calibrate_noise ? ", calibrated on frames 0 and 1" : "");
    else std::snprintf(test, sizeof test, "spread (min spread %.6g m)", pruning.min_spread_m);
    std::string camera = "off";
    if (static_camera) {
      camera = "on (";
      if (static_camera->noise) camera += "region noise on, ";
      camera += seed_test ? "seed test on)" : "seed test off)";
    }
    std::snprintf(b, sizeof b, "flow preset %s, track stride %d px, track length %d frames, static test %s, static camera %s, max width ",
                  flow::to_string(flow_preset), sampling.stride_px, pruning.length, test, camera.c_str());
    return b + (max_width > 0 ? std::to_string(max_width) + " px" : std::string("off"));
  }

  /// A compact, stable text of the parameters (part of cache keys).  The preset enters with
  /// its solver schedule and SIFT weight and scale, so a cache made under an earlier
  /// definition of a preset's name is not reused.
  std::string key() const {
    char b[480];
    const auto& m = static_camera;
    const flow::solver_parameters sp = flow::parameters_for(flow_preset);
    const auto energy = flow::make_default_energy(flow_preset);
    const auto& sift = energy.term<2>();
    std::snprintf(b, sizeof b, "flow=%s:%d/%d/%d/%d/%d/%d/%d/%.3g/%.3g|warm=%d|static=%d:%.6g:%.6g:%d:%d:%d|W=%d|eig=%.6g|L=%d|minL=%d|dz=%.6g/%.6g|fb=%.6g|spread=%.6g|step=%.6g/%.6g|crowd=%d:%.6g",
                  flow::to_string(flow_preset), sp.pyramid.max_levels, sp.finest_level, sp.warps, sp.irls_iterations,
                  sp.sor_iterations, sp.median_radius, int(sp.rigid_prior), static_cast<double>(sift.weight),
                  static_cast<double>(sift.matching.image_scale), int(warm_start), int(m.has_value()),
                  m ? m->intensity_change : 0.f, m ? m->depth_change_m : 0.f, m ? m->opening_radius_px : 0, m ? m->margin_px : 0,
                  m ? m->min_size_px : 0, sampling.stride_px, sampling.min_eigen_quality,
                  pruning.length, pruning.min_length, pruning.max_depth_jump_m, pruning.max_depth_jump_ratio,
                  pruning.max_fb_error_m, pruning.min_spread_m, pruning.max_step_m, pruning.max_step_fraction,
                  int(tracker.rule), tracker.min_separation_px);
    std::string k = b;
    if (max_width > 0) k += "|maxw=" + std::to_string(max_width);
    if (m && m->noise) {
      std::snprintf(b, sizeof b, "|region_noise=%.6g/%.6g/%.6g/%.6g:%.6g", m->noise->sigma_0_m, m->noise->sigma_2_per_m,
                    m->noise->z0_m, m->noise->scale, static_cast<double>(m->noise_z_score));
      k += b;
    }
    if (const auto& n = noise_aware) {
      std::snprintf(b, sizeof b, "|noise=%.6g/%.6g/%.6g/%.6g:%.6g:%.6g:%.6g:cal%d", n->noise.sigma_0_m, n->noise.sigma_2_per_m,
                    n->noise.z0_m, n->noise.scale, n->z_score, n->smoothing_sigma_frames, n->min_pixel_variance_px2,
                    int(calibrate_noise));
      k += b;
    }
    if (uses_seed_test()) {
      const auto& q = *seed_test;
      std::snprintf(b, sizeof b, "|seed=%.6g/%.6g/%.6g/%.6g:%.6g:%.6g:%d:%d", q.noise.sigma_0_m, q.noise.sigma_2_per_m, q.noise.z0_m,
                    q.noise.scale, q.z_score, static_cast<double>(q.intensity_change), q.radius_px, q.changed_frames);
      k += b;
    }
    return k;
  }
};

/// The pruning `video_tracking_params` asks for: `trajectory_pruning` (absolute static test),
/// or `noise_aware_pruning` when `noise` is set; then, when `seed` is set, an accepted track
/// that `seed` (kept up to date by `video_tracker`) calls static is `static_track` too.  One
/// policy type, so every tracker of the pipeline has one type whatever the static test.
struct video_pruning {
  track::trajectory_pruning base{};
  std::optional<track::noise_static_test> noise;
  std::shared_ptr<const track::seed_pixel_register> seed{};

  int max_steps() const noexcept { return base.max_steps(); }
  int min_steps() const noexcept { return base.min_steps(); }
  void validate() const {
    base.validate();
    if (noise) noise->validate();
  }
  track::stop_reason check(const track::track_step& s) const noexcept { return base.check(s); }
  track::verdict judge(const trajectory& t) const {
    const track::verdict v = noise ? track::noise_aware_pruning{base, *noise}.judge(t) : base.judge(t);
    return v == track::verdict::accepted && seed && seed->is_static(t) ? track::verdict::static_track : v;
  }
};
static_assert(track::PruningPolicy<video_pruning>);

/// Maps the pixels of `t` from an image of size `from` to the same scene in an image of size
/// `to` (one shrunk or grown from the other, flow::downscale): u' = (u + 0.5) W' / W - 0.5,
/// likewise v, pixel centres kept.
inline void map_pixels(trajectory& t, flow::frame_size from, flow::frame_size to) {
  if (from == to) return;
  const float sx = float(to.width) / float(from.width), sy = float(to.height) / float(from.height);
  for (auto& u : t.pixels) u = {(u.x() + 0.5f) * sx - 0.5f, (u.y() + 0.5f) * sy - 0.5f};
}

/// The tracker type of the pipeline.
using video_dense_tracker = track::dense_tracker<track::grid_sampling, track::median_flow_motion, video_pruning>;

/// Turns RGB-D frames pushed one at a time into trajectories with the settings of a
/// `video_tracking_params`: for each frame after the first, the scene flow from the previous
/// frame (the solver of `flow_preset` over `Energy`, in the motion region with
/// `static_camera`, from the previous flow with `warm_start`) or a flow the caller gives,
/// then the dense tracker (`video_pruning`).
///
/// Noise calibration (`calibrate_noise`, when a noise model is in use) needs frames 0 and 1,
/// so the tracker starts at the second push: `live()` is empty after the first frame, and the
/// trajectories are those of a tracker started on frame 0 (seeding depends on that frame only).
/// With `uses_seed_test()` the tracker keeps a `seed_pixel_register` of its live tracks (a few
/// numbers per track, no frames).
/// A frame with no depth at any pixel ends nothing: the step from it has no flow (NaN), the
/// tracks stop there and new ones start after it.  Frames must keep one size (else
/// `invalid_argument` naming the frame).  Not thread-safe.
///
/// Frames wider than `max_width` are shrunk on arrival (flow::downscale to
/// `working_size()`); everything after works on the shrunk frames, and what the tracker shows
/// of its work is in their pixels: the flow `push` returns, `last_frame()`, `live()`.  The
/// trajectories given to the sink have their pixels in the input's pixels,
/// u = (u' + 0.5) W / W' - 0.5 (likewise v), W and W' the input and working widths.
template <class Energy = flow::default_energy>
class video_tracker {
 public:
  explicit video_tracker(const video_tracking_params& p = {})
    requires std::same_as<Energy, flow::default_energy>
      : video_tracker(p, flow::make_default_energy(p.flow_preset)) {}
  video_tracker(const video_tracking_params& p, Energy energy)
      : params_(p), solver_(std::move(energy), flow::parameters_for(p.flow_preset)) {
    params_.validate();
  }
  // Not copyable: the tracker's pruning shares the seed register with this object.
  video_tracker(const video_tracker&) = delete;
  video_tracker& operator=(const video_tracker&) = delete;
  video_tracker(video_tracker&&) = default;
  video_tracker& operator=(video_tracker&&) = default;

  /// Pushes the next frame, solving the scene flow into it; finished, accepted tracks go to
  /// `sink`.  Returns the flow from the previous frame (nullptr for the first frame), valid
  /// until the next push.
  template <std::invocable<trajectory&&> Sink>
  const scene_flow_field* push(rgbd_frame frame, Sink&& sink) {
    if (!previous_) return start(std::move(frame));
    check_size(frame);
    frame = shrunk(std::move(frame));
    auto out = to_input(sink);
    begin(frame, out);
    const bool depthless = previous_->valid_depth_count() == 0;
    flow_ = depthless                             ? scene_flow_field(frame.width(), frame.height())
            : region_                             ? flow::solve_in_motion_region(solver_, *previous_, frame, *region_)
            : params_.warm_start && has_last_flow_ ? solver_.solve(*previous_, frame, flow_)
                                                   : solver_.solve(*previous_, frame);
    has_last_flow_ = !depthless;
    return advance(std::move(frame), out);
  }

  /// Pushes the next frame with `flow`, the scene flow from the previous frame to it (on the
  /// previous frame's pixels: the input's, shrunk here as the frames are, or those of
  /// `working_size()`; ignored for the first frame), instead of solving it.
  template <std::invocable<trajectory&&> Sink>
  const scene_flow_field* push(rgbd_frame frame, scene_flow_field flow, Sink&& sink) {
    if (!previous_) return start(std::move(frame));
    check_size(frame);
    frame = shrunk(std::move(frame));
    auto out = to_input(sink);
    begin(frame, out);
    const bool input_sized = flow.width() == input_.width && flow.height() == input_.height;
    flow_ = working_ != input_ && input_sized ? flow::downscale(flow, working_) : std::move(flow);
    has_last_flow_ = true;
    return advance(std::move(frame), out);
  }

  /// Ends every live track, sending the accepted ones to `sink`.  Throws `invalid_argument`
  /// when fewer than two frames were pushed (no motion can be seen).
  template <std::invocable<trajectory&&> Sink>
  void finish(Sink&& sink) {
    if (frames_ < 2) throw invalid_argument("video_tracker: a one-frame video has no motion to track");
    tracker_->finish(to_input(sink));
  }

  /// The live tracks, oldest first (empty before the second frame).
  const std::vector<trajectory>& live() const noexcept { return tracker_ ? tracker_->live() : no_tracks_; }
  /// What happened to the tracks so far (all zero before the second frame).
  track::tracker_statistics statistics() const { return tracker_ ? tracker_->statistics() : track::tracker_statistics{}; }
  /// The last frame pushed, at `working_size()`.  Precondition: frames() > 0.
  const rgbd_frame& last_frame() const noexcept { return *previous_; }
  /// The size of the frames pushed (0 x 0 before the first).
  flow::frame_size input_size() const noexcept { return input_; }
  /// The size the frames are tracked at: `input_size()` shrunk to `max_width`
  /// (flow::limited_size; 0 x 0 before the first frame).
  flow::frame_size working_size() const noexcept { return working_; }
  /// `t` (e.g. a track of `live()`) with its pixels mapped from the working size to the
  /// input's, as the sink receives finished tracks; unchanged when the two sizes agree.
  trajectory in_input_pixels(trajectory t) const {
    map_pixels(t, working_, input_);
    return t;
  }
  /// Frames pushed.
  std::size_t frames() const noexcept { return frames_; }
  /// The settings, as given.
  const video_tracking_params& params() const noexcept { return params_; }
  /// The scale `estimate_noise_scale` measured on frames 0 and 1 (1 when not calibrated).
  double noise_scale() const noexcept { return noise_scale_; }

 private:
  const scene_flow_field* start(rgbd_frame frame) {
    const flow::frame_size in{frame.width(), frame.height()};
    if (in.width < 1 || in.height < 1) throw invalid_argument("video_tracker: frame 0 is empty");
    input_ = in;
    working_ = flow::limited_size(in.width, in.height, params_.max_width);
    previous_ = shrunk(std::move(frame));
    frames_ = 1;
    return nullptr;
  }

  void check_size(const rgbd_frame& frame) const {
    if (frame.width() != input_.width || frame.height() != input_.height)
      throw invalid_argument("video_tracker: frame " + std::to_string(frames_) + " is " + std::to_string(frame.width()) + "x" +
                             std::to_string(frame.height()) + ", frame 0 was " + std::to_string(input_.width) + "x" +
                             std::to_string(input_.height));
  }

  /// `frame` at the working size; a frame to shrink is validated first (the means would hide
  /// a zero or negative depth, a NaN intensity spreads), so an error names the input's pixel.
  rgbd_frame shrunk(rgbd_frame frame) const {
    if (working_ == input_) return frame;
    frame.validate();
    return flow::downscale(frame, working_);
  }

  /// `sink` receiving trajectories with their pixels mapped back to the input's.
  template <class Sink>
  auto to_input(Sink& sink) const {
    return [&sink, this](trajectory&& t) { sink(in_input_pixels(std::move(t))); };
  }

  /// At the second frame: calibrates the noise models on frames 0 and 1, then starts the
  /// tracker on frame 0.
  template <class Sink>
  void begin(const rgbd_frame& frame, Sink& sink) {
    if (tracker_) return;
    region_ = params_.static_camera;
    std::optional<track::noise_static_test> noise = params_.noise_aware;
    std::optional<track::seed_pixel_test> seed;
    if (params_.uses_seed_test()) seed = params_.seed_test;
    if (params_.calibrate_noise && (noise || (region_ && region_->noise) || seed)) {
      const sensor_noise& model = noise ? noise->noise : region_ && region_->noise ? *region_->noise : seed->noise;
      if (const double s = estimate_noise_scale(*previous_, frame, model); s > 0) {
        noise_scale_ = s;
        if (noise) noise->noise.scale *= s;
        if (region_ && region_->noise) region_->noise->scale *= s;
        if (seed) seed->noise.scale *= s;
      }
    }
    if (seed) seeds_ = std::make_shared<track::seed_pixel_register>(*seed);
    tracker_.emplace(params_.sampling, track::median_flow_motion{}, video_pruning{params_.pruning, noise, seeds_}, params_.tracker);
    tracker_->push(*previous_, sink);
    if (seeds_) seeds_->enrol(tracker_->live(), *previous_);
  }

  template <class Sink>
  const scene_flow_field* advance(rgbd_frame frame, Sink& sink) {
    if (seeds_) seeds_->observe(tracker_->live(), frame, tracker_->frame_index() + 1);
    tracker_->push(frame, flow_, nullptr, sink);
    if (seeds_) seeds_->enrol(tracker_->live(), frame);
    previous_ = std::move(frame);
    ++frames_;
    return &flow_;
  }

  video_tracking_params params_;
  flow::scene_flow_solver<Energy> solver_;
  std::optional<flow::motion_region_params> region_;
  std::shared_ptr<track::seed_pixel_register> seeds_;  // shared with the tracker's video_pruning
  std::optional<video_dense_tracker> tracker_;
  std::optional<rgbd_frame> previous_;  // at the working size
  flow::frame_size input_{}, working_{};
  scene_flow_field flow_;
  bool has_last_flow_ = false;
  std::size_t frames_ = 0;
  double noise_scale_ = 1;
  static inline const std::vector<trajectory> no_tracks_{};
};

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_VIDEO_TRACKER_HPP
