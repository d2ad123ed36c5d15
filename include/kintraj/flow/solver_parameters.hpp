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
///   realtime: 5 levels and SIFT at half size: >= 30 pairs/s at 320x240 on two cores and
///             large motions too (beats OpenCV DIS medium on Middlebury Teddy);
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

/// How the coarse-to-fine solver iterates (docs/scene_flow.md, "Solver").  Defaults = `balanced`.
struct solver_parameters {
  pyramid_parameters pyramid{};  ///< levels, scale factor, smallest level, pre-smoothing
  int finest_level = 1;          ///< last level solved (0 = full resolution; 1 = half, then upsampled)
  int warps = 4;                 ///< re-linearisations (warps) per level (>= 1)
  int irls_iterations = 1;       ///< lagged-weight IRLS iterations per warp (>= 1)
  int sor_iterations = 8;        ///< red-black SOR sweeps per IRLS iteration (>= 1)
  float sor_relaxation = 1.6f;   ///< SOR over-relaxation omega, in (0, 2)
  int median_radius = 2;         ///< (2r+1)^2 median filter of the flow after each warp; 0 = off
  bool record_energy = false;    ///< evaluate E(v) after each warp into solve_report::energy (costs time)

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
  }
};

/// The solver parameters of a preset (docs/scene_flow.md, "Presets"):
///   fast:     4 levels, stop at half resolution, 2 warps x 1 IRLS x 15 SOR sweeps, 3x3 median;
///   realtime: as fast with 5 levels (the SIFT term, make_default_energy, does the large motions);
///   balanced: 5 levels, stop at half resolution, 4 warps x 1 IRLS x 8 SOR sweeps, 5x5 median;
///   accurate: as balanced but solved down to full resolution.
inline solver_parameters parameters_for(preset p) {
  solver_parameters s;
  switch (p) {
    case preset::fast:
    case preset::realtime:
      s.pyramid = {p == preset::fast ? 4 : 5, 0.5f, 16, 0.f};
      s.finest_level = 1;
      s.warps = 2;
      s.irls_iterations = 1;
      s.sor_iterations = 15;
      s.median_radius = 1;
      break;
    case preset::accurate:
      s.finest_level = 0;
      break;
    case preset::balanced:
      break;
  }
  return s;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_SOLVER_PARAMETERS_HPP
