#ifndef KINTRAJ_FLOW_ESTIMATE_SCENE_FLOW_HPP
#define KINTRAJ_FLOW_ESTIMATE_SCENE_FLOW_HPP

/// \file
/// The default energy (brightness + depth + SIFT matching + edge-aware TV, all Charbonnier)
/// with its preset weights, and the one-call `estimate_scene_flow`.

#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/flow/brightness_constancy.hpp"
#include "kintraj/flow/charbonnier.hpp"
#include "kintraj/flow/depth_constancy.hpp"
#include "kintraj/flow/edge_aware_smoothness.hpp"
#include "kintraj/flow/scene_flow_energy.hpp"
#include "kintraj/flow/scene_flow_solver.hpp"
#include "kintraj/flow/solver_parameters.hpp"
#include "kintraj/flow/sparse_matching.hpp"

namespace kintraj::flow {

/// E = E_D (brightness + depth) + E_M (SIFT matches) + E_R (edge-aware TV), Charbonnier throughout.
using default_energy = scene_flow_energy<brightness_constancy<charbonnier<float>>, depth_constancy<charbonnier<float>>,
                                         sparse_matching<charbonnier<float>>, edge_aware_smoothness<charbonnier<float>>>;

/// The default energy with the weights of a preset (tuned on Middlebury Teddy and the TUM
/// pair; docs/scene_flow.md): `fast` and `realtime` drop the SIFT term (`realtime` starts from
/// DIS instead, solver_parameters), `balanced` detects SIFT at half size, `accurate` at full
/// size.  All but `fast` turn the depth term off across depth edges (max_slope 3) and weigh
/// it 0.5 (`fast`, `realtime`: 1).
/// Units: brightness eps in intensity [0, 1], depth and matching eps in metres, regulariser
/// eps in metres per frame per pixel, alpha per (metre per pixel).
inline default_energy make_default_energy(preset p = preset::balanced) {
  brightness_constancy<charbonnier<float>> b{{1e-3f}, 1.f};
  depth_constancy<charbonnier<float>> d{{1e-2f}, 1.f};
  sparse_matching<charbonnier<float>> m;
  m.penalty = {1e-2f};
  m.weight = 0.2f;
  m.level_gain = 2.f;
  edge_aware_smoothness<charbonnier<float>> r{{1e-3f}, 5.f, 10.f};
  if (p == preset::fast || p == preset::realtime) m.weight = 0.f;  // no SIFT
  if (p != preset::fast) d.max_slope = 3.f;  // real depth edges: TUM -1.0 mm, Teddy -0.4 mm
  if (p == preset::balanced || p == preset::accurate) d.weight = 0.5f;
  if (p == preset::balanced) {
    // SIFT on the half-size image (about 4x cheaper; Teddy RMS_OF 0.77 instead of 0.71 px) with
    // a neighbourhood of 3 level pixels to make up for the sparser matches.
    m.matching.image_scale = 0.5f;
    m.radius = 3;
  }
  return default_energy(b, d, m, r);
}

/// The solver of preset `p`: its default energy (make_default_energy) with its solver
/// parameters (parameters_for).  The one place where a preset's name becomes a solver: every
/// program, benchmark and pipeline stage that runs a preset builds it here.
inline scene_flow_solver<default_energy> make_solver(preset p = preset::balanced) {
  return scene_flow_solver<default_energy>(make_default_energy(p), parameters_for(p));
}

/// The scene flow from `t` to `t1` with the solver of `p` (make_solver).
inline scene_flow_field estimate_scene_flow(const rgbd_frame& t, const rgbd_frame& t1, preset p = preset::balanced) {
  return make_solver(p).solve(t, t1);
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_ESTIMATE_SCENE_FLOW_HPP
