#ifndef KINTRAJ_FLOW_SOLVER_PARAMETERS_HPP
#define KINTRAJ_FLOW_SOLVER_PARAMETERS_HPP

/// \file
/// The scene-flow solver's parameters (a plain aggregate) and its four presets.

#include <string>
#include <string_view>

#include "kintraj/core/error.hpp"
#include "kintraj/flow/pyramid.hpp"

namespace kintraj::flow {

/// Speed / accuracy trade-offs; `balanced` is the default (docs/scene_flow.md, docs/performance.md).
///   fast:     no SIFT term, 4 levels: small inter-frame motion only (a static camera at 30 fps,
///             e.g. gestures); the cheapest;
///   realtime: a DIS initialisation refined by one variational warp at quarter and half size,
///             no SIFT: more accurate than OpenCV DIS medium + depth (Teddy, TUM, rendered
///             scenes) and faster at 320x240 and 640x480 where OpenCV's loops share OpenMP's
///             threads (`run_opencv_on_openmp`, as the programs do: median 1.40x and 1.52x its
///             frame rate over six runs, against 1.13x and 1.19x with OpenCV's own pool;
///             docs/performance.md, "One thread pool");
///   balanced: the default; accurate: solved down to full resolution, full-size SIFT.
enum class preset { fast, realtime, balanced, accurate };

/// "fast", "realtime", "balanced" or "accurate"; throws `invalid_argument` on anything else.
inline preset preset_from_string(std::string_view s) {
  if (s == "fast") return preset::fast;
  if (s == "realtime") return preset::realtime;
  if (s == "balanced") return preset::balanced;
  if (s == "accurate") return preset::accurate;
  throw invalid_argument("unknown preset '" + std::string(s) + "' (expected fast, realtime, balanced or accurate)");
}

inline const char* to_string(preset p) noexcept {
  switch (p) {
    case preset::fast: return "fast";
    case preset::realtime: return "realtime";
    case preset::accurate: return "accurate";
    default: return "balanced";
  }
}

/// Where the solve starts (docs/scene_flow.md, "Initialisation"):
///   zero: v = 0 at the coarsest level (or the warm start given to `solve`);
///   dis:  OpenCV's DIS optical flow (Kroeger et al., ECCV 2016) on the intensities of pyramid
///         level `dis_level`, lifted to 3-D through that level's two depth maps, is the start
///         at level `coarsest_level`; the variational warps refine it from there.
enum class initialisation { zero, dis };

/// How the coarse-to-fine solver iterates (docs/scene_flow.md, "Solver").  Defaults = `balanced`.
struct solver_parameters {
  pyramid_parameters pyramid{};  ///< levels, scale factor, smallest level, pre-smoothing
  int finest_level = 1;          ///< last level solved (0 = full resolution; 1 = half, then upsampled)
  int warps = 4;                 ///< re-linearisations (warps) per level (>= 1)
  int irls_iterations = 1;       ///< lagged-weight IRLS iterations per warp (>= 1)
  int sor_iterations = 8;        ///< red-black SOR sweeps per IRLS iteration (>= 1)
  float sor_relaxation = 1.6f;   ///< SOR over-relaxation omega, in (0, 2)
  int median_radius = 2;         ///< (2r+1)^2 median filter of the flow after each warp (r > 2: over the pixels with depth); 0 = off
  bool record_energy = false;    ///< evaluate E(v) after each warp into solve_report::energy (costs time)
  float damping = 1e-3f;         ///< proximal damping of each pixel's 3x3 system, per unit of its data trace (>= 0; 0 = off)
  int coarsest_level = -1;       ///< first level solved (-1 = the pyramid's coarsest); coarser levels are skipped
  initialisation init = initialisation::zero;  ///< the start when `solve` gets no warm start
  int dis_preset = 1;            ///< cv::DISOpticalFlow preset: 0 ultrafast, 1 fast, 2 medium
  int dis_level = 1;             ///< pyramid level whose images DIS runs on (a finer one where it is < 128 px wide)
  bool rigid_prior = true;       ///< regularise v - o, o the flow of the scene's dominant rigid motion, refitted before each warp

  /// Throws `invalid_argument` naming the first bad field.
  void validate() const {
    if (pyramid.max_levels < 1) throw invalid_argument("solver_parameters: pyramid.max_levels must be >= 1");
    if (!(pyramid.scale_factor > 0.3f && pyramid.scale_factor <= 0.95f))
      throw invalid_argument("solver_parameters: pyramid.scale_factor must be in (0.3, 0.95]");
    if (pyramid.min_width < 4) throw invalid_argument("solver_parameters: pyramid.min_width must be >= 4");
    if (finest_level < 0 || finest_level >= pyramid.max_levels)
      throw invalid_argument("solver_parameters: finest_level must be in [0, max_levels)");
    if (warps < 1 || irls_iterations < 1 || sor_iterations < 1)
      throw invalid_argument("solver_parameters: warps, irls_iterations and sor_iterations must be >= 1");
    if (!(sor_relaxation > 0.f && sor_relaxation < 2.f))
      throw invalid_argument("solver_parameters: sor_relaxation must be in (0, 2)");
    if (median_radius < 0) throw invalid_argument("solver_parameters: median_radius must be >= 0");
    if (!(damping >= 0.f && damping < 1.f)) throw invalid_argument("solver_parameters: damping must be in [0, 1)");
    if (coarsest_level < -1 || coarsest_level >= pyramid.max_levels)
      throw invalid_argument("solver_parameters: coarsest_level must be -1 or in [0, max_levels)");
    if (coarsest_level >= 0 && coarsest_level < finest_level)
      throw invalid_argument("solver_parameters: coarsest_level must be >= finest_level");
    if (dis_preset < 0 || dis_preset > 2) throw invalid_argument("solver_parameters: dis_preset must be 0, 1 or 2");
    if (dis_level < 0 || dis_level >= pyramid.max_levels)
      throw invalid_argument("solver_parameters: dis_level must be in [0, max_levels)");
  }
};

/// The solver parameters of a preset (docs/scene_flow.md, "Presets"):
///   fast:     4 levels, stop at half resolution, 2 warps x 1 IRLS x 15 SOR sweeps, 3x3 median,
///             no damping, replicated border derivatives (pyramid_parameters::unbiased_borders);
///   realtime: DIS (medium preset) on the half-size images as the start at quarter size, then
///             1 warp x 1 IRLS x 6 SOR sweeps at quarter and at half size, 5x5 median (3 levels);
///   balanced: 5 levels, stop at half resolution, 4 warps x 1 IRLS x 8 SOR sweeps, 5x5 median,
///             the rigid prior;
///   accurate: as balanced but solved down to full resolution, with a 9x9 median over the
///             pixels with depth.
/// `fast` and `realtime` leave the rigid prior off.
inline solver_parameters parameters_for(preset p) {
  solver_parameters s;
  switch (p) {
    case preset::fast:
      // No damping: the online recogniser and the gesture demo run this preset on small
      // motions and were tuned on its undamped iterates; with the damping the online test's
      // boundaries moved (within 1 s: 3 of 4 correct instead of 4 of 4).
      s.damping = 0.f;
      // No rigid prior: a static camera's dominant motion is zero, the prior's fit is cost only.
      s.rigid_prior = false;
      // The replicated border stencils too (docs/scene_flow.md, "Image borders"): the unbiased
      // ones took the flow's inward drift at the border away (0.31 -> 0.01 px/frame at 2x noise)
      // but moved what this preset's tuned users see: the static-surface test's wall at 4 m, x1
      // noise, 2.6% -> 16% of tracks; the online test's boundaries 3 of 4 within 1 s.
      s.pyramid = {4, 0.5f, 16, 0.f, false};
      s.finest_level = 1;
      s.warps = 2;
      s.irls_iterations = 1;
      s.sor_iterations = 15;
      s.median_radius = 1;
      break;
    case preset::realtime:
      s.pyramid = {3, 0.5f, 16, 0.f};
      s.finest_level = 1;
      s.coarsest_level = 2;
      s.init = initialisation::dis;
      s.dis_preset = 2;
      s.dis_level = 1;
      s.warps = 1;
      s.irls_iterations = 1;
      s.sor_iterations = 6;
      s.median_radius = 2;
      // The rigid prior (an earlier, unweighted version of its fit) measured 29.5 -> 28.5 mm on
      // the TUM pair, Teddy and the rendered scenes unchanged, for ~5-8 % of the solve: not
      // taken, this preset's margin over DIS's frame rate is that small (docs/scene_flow.md,
      // "Rigid prior").
      s.rigid_prior = false;
      break;
    case preset::accurate:
      // A 9x9 median over the pixels with depth: Teddy 1.43 -> 1.13 mm with the depth-edge test,
      // but 6x the 5x5 median's cost (docs/scene_flow.md), so balanced keeps the 5x5.
      s.finest_level = 0;
      s.median_radius = 4;
      break;
    case preset::balanced:
      break;
  }
  return s;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_SOLVER_PARAMETERS_HPP
