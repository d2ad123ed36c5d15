#ifndef KINTRAJ_PIPELINE_TRACK_VIDEO_HPP
#define KINTRAJ_PIPELINE_TRACK_VIDEO_HPP

/// \file
/// The RGB-D -> 3D+t trajectories pipeline: the scene flow between consecutive
/// frames of any frame source, fed to a dense tracker (the seed paper's Sec. 2).

#include <concepts>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/frame_source.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/sensor_noise.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/flow/motion_region.hpp"
#include "kintraj/flow/scene_flow_solver.hpp"
#include "kintraj/flow/solver_parameters.hpp"
#include "kintraj/track/dense_tracker.hpp"
#include "kintraj/track/grid_sampling.hpp"
#include "kintraj/track/noise_aware_pruning.hpp"
#include "kintraj/track/trajectory_pruning.hpp"

namespace kintraj::pipeline {

/// Everything that decides the trajectories of a video (a plain aggregate).
struct video_tracking_params {
  flow::preset flow_preset = flow::preset::balanced;  ///< the scene-flow solver's preset
  /// Start each solve from the previous pair's flow (sequences move smoothly); off by
  /// default; not combined with `static_camera`.
  bool warm_start = false;
  /// Fixed camera: solve only where the frames change, zero motion elsewhere
  /// (flow/motion_region.hpp).  Off (nullopt) by default; wrong for a moving camera.
  std::optional<flow::motion_region_params> static_camera;
  track::grid_sampling sampling{};
  track::trajectory_pruning pruning{};
  /// The noise-aware static test (track/noise_aware_pruning.hpp) in place of
  /// `pruning.min_spread_m` (then unused); nullopt = the absolute threshold.
  std::optional<track::noise_static_test> noise_aware;
  /// Multiply the noise models of `noise_aware` and of `static_camera->noise` by the scale
  /// `estimate_noise_scale` measures on the first two frames (a sensor noisier or quieter than
  /// the model; the frames must show a mostly static scene, as a fixed camera does).
  bool calibrate_noise = true;
  track::dense_tracker_options tracker{};

  /// A compact, stable text of the parameters (part of cache keys).  The preset enters with
  /// its solver schedule and SIFT weight and scale, so a cache made under an earlier
  /// definition of a preset's name is not reused.
  std::string key() const {
    char b[480];
    const auto& m = static_camera;
    const flow::solver_parameters sp = flow::parameters_for(flow_preset);
    const auto energy = flow::make_default_energy(flow_preset);
    const auto& sift = energy.term<2>();
    std::snprintf(b, sizeof b, "flow=%s:%d/%d/%d/%d/%d/%d/%.3g/%.3g|warm=%d|static=%d:%.6g:%.6g:%d:%d:%d|W=%d|eig=%.6g|L=%d|minL=%d|dz=%.6g/%.6g|fb=%.6g|spread=%.6g|step=%.6g/%.6g|crowd=%d:%.6g",
                  flow::to_string(flow_preset), sp.pyramid.max_levels, sp.finest_level, sp.warps, sp.irls_iterations,
                  sp.sor_iterations, sp.median_radius, static_cast<double>(sift.weight),
                  static_cast<double>(sift.matching.image_scale), int(warm_start), int(m.has_value()),
                  m ? m->intensity_change : 0.f, m ? m->depth_change_m : 0.f, m ? m->opening_radius_px : 0, m ? m->margin_px : 0,
                  m ? m->min_size_px : 0, sampling.stride_px, sampling.min_eigen_quality,
                  pruning.length, pruning.min_length, pruning.max_depth_jump_m, pruning.max_depth_jump_ratio,
                  pruning.max_fb_error_m, pruning.min_spread_m, pruning.max_step_m, pruning.max_step_fraction,
                  int(tracker.rule), tracker.min_separation_px);
    std::string k = b;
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
    return k;
  }
};

/// Observer of the pipeline: called after each frame with its index, the frame, and the
/// flow into it (nullptr for the first frame).  Used for progress and figures.
using video_observer = std::function<void(std::size_t, const rgbd_frame&, const scene_flow_field*)>;

/// The accepted trajectories of every frame `source` yields, in the order they finish, with
/// the scene flow of `energy` (any `scene_flow_energy<Terms...>`) and the solver of the preset.
/// Frames must share one size (a change throws `invalid_argument`); a source with fewer
/// than two frames throws `invalid_argument` (no motion can be seen in it).  A frame with
/// no depth at any pixel ends no video: the step from it has no flow, tracks resume after it.
/// With `p.noise_aware` the tracker prunes with `track::noise_aware_pruning` (p.pruning's stop rules and
/// erratic test, the noise-relative static test), and with `p.calibrate_noise` its noise model
/// and the motion region's (when it has one) are scaled by `estimate_noise_scale` of frames 0 and 1.
template <kintraj::FrameSource Source, class Energy>
  requires(!std::same_as<std::remove_cvref_t<Energy>, video_tracking_params>)
std::vector<trajectory> track_video(Source& source, Energy energy, const video_tracking_params& p = {},
                                    const video_observer& observe = {}) {
  flow::scene_flow_solver<Energy> solver(std::move(energy), flow::parameters_for(p.flow_preset));
  std::vector<trajectory> out;
  std::optional<rgbd_frame> previous = source.next();
  if (!previous) throw invalid_argument("track_video: the video has no frames");
  std::optional<rgbd_frame> frame = source.next();
  std::optional<flow::motion_region_params> region = p.static_camera;
  std::optional<track::noise_static_test> noise_test = p.noise_aware;
  if (p.calibrate_noise && (noise_test || (region && region->noise)) && frame && frame->width() == previous->width() &&
      frame->height() == previous->height())
    if (const double s = estimate_noise_scale(*previous, *frame, noise_test ? noise_test->noise : *region->noise); s > 0) {
      if (noise_test) noise_test->noise.scale *= s;
      if (region && region->noise) region->noise->scale *= s;
    }
  auto run = [&](auto& tracker) {
    auto sink = [&](trajectory&& t) { out.push_back(std::move(t)); };
    tracker.push(*previous, sink);
    if (observe) observe(0, *previous, nullptr);
    std::size_t i = 1;
    std::optional<scene_flow_field> last_flow;
    for (; frame; frame = source.next()) {
      if (frame->width() != previous->width() || frame->height() != previous->height())
        throw invalid_argument("track_video: frame " + std::to_string(i) + " is " + std::to_string(frame->width()) + "x" +
                               std::to_string(frame->height()) + ", frame 0 was " + std::to_string(previous->width()) +
                               "x" + std::to_string(previous->height()));
      // A frame without depth at any pixel (a sensor dropout, a clip that starts before the
      // depth stream) holds no track and seeds none: the step gets no flow (NaN), the
      // video goes on.
      const bool depthless = previous->valid_depth_count() == 0;
      scene_flow_field v = depthless ? scene_flow_field(frame->width(), frame->height())
                           : region ? flow::solve_in_motion_region(solver, *previous, *frame, *region)
                           : p.warm_start && last_flow ? solver.solve(*previous, *frame, *last_flow)
                                                       : solver.solve(*previous, *frame);
      tracker.push(*frame, v, nullptr, sink);
      if (observe) observe(i, *frame, &v);
      if (p.warm_start) {
        if (depthless) last_flow.reset();  // no flow to start the next step from
        else last_flow = std::move(v);
      }
      previous = std::move(frame);
      ++i;
    }
    if (i < 2) throw invalid_argument("track_video: a one-frame video has no motion to track");
    tracker.finish(sink);
  };
  if (!noise_test) {
    track::dense_tracker<> tracker(p.sampling, {}, p.pruning, p.tracker);
    run(tracker);
    return out;
  }
  const track::noise_aware_pruning pruning{p.pruning, *noise_test};
  track::dense_tracker<track::grid_sampling, track::median_flow_motion, track::noise_aware_pruning> tracker(p.sampling, {}, pruning, p.tracker);
  run(tracker);
  return out;
}

/// `track_video` with the solver of `p.flow_preset` (flow::make_solver).
template <kintraj::FrameSource Source>
std::vector<trajectory> track_video(Source& source, const video_tracking_params& p = {},
                                    const video_observer& observe = {}) {
  return track_video(source, flow::make_default_energy(p.flow_preset), p, observe);
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_TRACK_VIDEO_HPP
