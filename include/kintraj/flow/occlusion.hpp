#ifndef KINTRAJ_FLOW_OCCLUSION_HPP
#define KINTRAJ_FLOW_OCCLUSION_HPP

/// \file
/// Occlusions and outliers of a scene flow, found by a forward-backward check and filled from
/// the same surface: `forward_backward_check` (Sundaram, Brox & Keutzer, ECCV 2010, Eq. 5, on
/// the image-plane flow the scene flows imply), `fill_inconsistent` (each flagged pixel takes
/// the mean flow of the consistent pixels near it at its own depth) and
/// `solve_with_occlusion_fill` (both directions with one solver, the check, the fill).  The
/// energy's data terms are wrong where a point of frame t is hidden in frame t+1, and there
/// the regulariser's fill-in is all the solver has; the check finds those pixels because the
/// backward flow does not lead back.  docs/scene_flow.md, "Occlusions".

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/detail/bilinear.hpp"
#include "kintraj/detail/openmp.hpp"

namespace kintraj::flow {

/// The thresholds of the forward-backward check (Sundaram et al. 2010, Eq. 5, their values):
/// the forward flow w at x is inconsistent when the backward flow w^ at x + w does not lead
/// back, |w + w^|^2 > relative (|w|^2 + |w^|^2) + absolute_px2.  The relative part allows for
/// the error growing with the motion, the absolute part for sub-pixel error at no motion.
struct consistency_params {
  double relative = 0.01;     ///< share of the squared motion allowed as error
  double absolute_px2 = 0.5;  ///< squared pixels allowed at any motion
};

/// The pixels of frame t whose forward flow `fwd` (t -> t+1) the backward flow `bwd`
/// (t+1 -> t, on frame t+1's pixels) does not confirm: 255 where |w + w^(x + w)|^2 exceeds the
/// bound of `p`, or where x + w leaves the image (the point is not seen in t+1); 0 where the
/// flows agree, where `fwd` has no estimate (NaN) and where `bwd` has none at x + w (bilinear,
/// so next to a hole: nothing to check against, which is not evidence of an occlusion).
/// Throws `invalid_argument` when the four planes differ in size or a threshold is negative
/// or not finite.
inline image<std::uint8_t> forward_backward_check(const optical_flow_field& fwd, const optical_flow_field& bwd,
                                                  const consistency_params& p = {}) {
  const int w = fwd.u.width(), h = fwd.u.height();
  if (!fwd.v.same_size(fwd.u) || !bwd.u.same_size(fwd.u) || !bwd.v.same_size(fwd.u))
    throw invalid_argument("forward_backward_check: the forward and backward flows must have one size (forward " +
                           std::to_string(w) + "x" + std::to_string(h) + ", backward " + std::to_string(bwd.u.width()) +
                           "x" + std::to_string(bwd.u.height()) + ")");
  if (!(p.relative >= 0 && std::isfinite(p.relative) && p.absolute_px2 >= 0 && std::isfinite(p.absolute_px2)))
    throw invalid_argument("forward_backward_check: the thresholds must be finite and >= 0");
  image<std::uint8_t> out(w, h, std::uint8_t{0});
  KINTRAJ_OMP_PARALLEL_FOR_IF(h >= 64)  // every pixel on its own: the same mask on any thread count
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float u = fwd.u(x, y), v = fwd.v(x, y);
      if (std::isnan(u) || std::isnan(v)) continue;
      const float x2 = static_cast<float>(x) + u, y2 = static_cast<float>(y) + v;
      if (!(x2 >= 0.f && y2 >= 0.f && x2 <= static_cast<float>(w - 1) && y2 <= static_cast<float>(h - 1))) {
        out(x, y) = 255;  // leaves the image: not seen in frame t+1
        continue;
      }
      const double ub = kintraj::detail::bilinear(bwd.u, x2, y2), vb = kintraj::detail::bilinear(bwd.v, x2, y2);
      if (std::isnan(ub) || std::isnan(vb)) continue;
      const double eu = u + ub, ev = v + vb;
      const double bound = p.relative * (double(u) * u + double(v) * v + ub * ub + vb * vb) + p.absolute_px2;
      if (eu * eu + ev * ev > bound) out(x, y) = 255;
    }
  return out;
}

/// The forward-backward check of two scene flows: `fwd` from frame `t` to `t1`, `bwd` from
/// `t1` to `t`, each turned into the image-plane flow it implies through its own frame's depth
/// and camera (`to_optical_flow`).  Throws `invalid_argument` when the sizes differ.
inline image<std::uint8_t> forward_backward_check(const scene_flow_field& fwd, const rgbd_frame& t,
                                                  const scene_flow_field& bwd, const rgbd_frame& t1,
                                                  const consistency_params& p = {}) {
  if (fwd.width() != t.width() || fwd.height() != t.height() || bwd.width() != t1.width() ||
      bwd.height() != t1.height() || !t.depth_m.same_size(t1.depth_m))
    throw invalid_argument("forward_backward_check: the flows and frames must have one size");
  return forward_backward_check(to_optical_flow(fwd, t.depth_m, t.camera), to_optical_flow(bwd, t1.depth_m, t1.camera), p);
}

/// How `fill_inconsistent` looks for a flagged pixel's surface.
struct occlusion_fill_params {
  /// The largest half-width of the search window, pixels; the windows grow 2, 4, 8, ... up to
  /// it and the first with a consistent pixel on the same surface is used.
  int radius_px = 16;
  /// "The same surface": |Z_q - Z_x| <= depth_tolerance Z_x.  0.03 is about ten times the
  /// Kinect v1's axial noise at 2 m (core/sensor_noise.hpp) and the depth change of a surface
  /// slanted 45 degrees across a 16-pixel window at 525 px focal length; docs/scene_flow.md
  /// measures 0.01 to 0.1 to change Teddy's and TUM's scores by less than 0.05 px RMS.
  double depth_tolerance = 0.03;
};

/// `flow` with each pixel flagged in `flagged` (non-zero) replaced by the mean flow of the
/// unflagged pixels with an estimate in the smallest window (half-width 2, 4, 8, ...,
/// `p.radius_px`) that holds any at its own depth (within `p.depth_tolerance` Z).  A hidden
/// point of frame t lies on a surface that other, visible pixels of frame t also see, and in
/// RGB-D video its depth says which: the measured depth keeps the fill from taking the
/// occluder's motion.  Flagged pixels without depth or without such a neighbour keep their
/// flow; unflagged pixels are unchanged.  Throws `invalid_argument` on a size mismatch or a
/// parameter out of range.
inline scene_flow_field fill_inconsistent(const scene_flow_field& flow, const image<std::uint8_t>& flagged,
                                          const image<float>& depth_m, const occlusion_fill_params& p = {}) {
  const int w = flow.width(), h = flow.height();
  if (flagged.width() != w || flagged.height() != h || depth_m.width() != w || depth_m.height() != h)
    throw invalid_argument("fill_inconsistent: the flow, the mask and the depth must have one size");
  if (p.radius_px < 1) throw invalid_argument("fill_inconsistent: radius_px must be >= 1");
  if (!(p.depth_tolerance >= 0 && std::isfinite(p.depth_tolerance)))
    throw invalid_argument("fill_inconsistent: depth_tolerance must be finite and >= 0");
  scene_flow_field out = flow;
  // Rows differ in how many flagged pixels they hold: two at a time to the next free thread.
  // Every pixel reads `flow` and writes only `out`, so the result does not depend on the threads.
  KINTRAJ_OMP_PARALLEL_FOR_DYNAMIC2_IF(h >= 64)
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!flagged(x, y) || !flow.valid(x, y)) continue;
      const float z = depth_m(x, y);
      if (!(std::isfinite(z) && z > 0)) continue;
      const float tol = static_cast<float>(p.depth_tolerance) * z;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (int r = std::min(2, p.radius_px);; r = std::min(2 * r, p.radius_px)) {
        for (int qy = std::max(0, y - r); qy <= std::min(h - 1, y + r); ++qy)
          for (int qx = std::max(0, x - r); qx <= std::min(w - 1, x + r); ++qx) {
            if (flagged(qx, qy) || !flow.valid(qx, qy)) continue;
            const float zq = depth_m(qx, qy);
            if (!(std::abs(zq - z) <= tol)) continue;  // NaN depth fails too
            sum += flow(qx, qy).cast<double>();
            ++n;
          }
        if (n > 0 || r == p.radius_px) break;
      }
      if (n > 0) out.set(x, y, (sum / n).cast<float>());
    }
  return out;
}

/// What `solve_with_occlusion_fill` returns: the filled forward flow and the check's mask.
struct occlusion_filled_flow {
  scene_flow_field flow;             ///< t -> t1, flagged pixels filled
  image<std::uint8_t> inconsistent;  ///< 255 where the check flagged the raw forward flow
};

/// The scene flow from `t` to `t1` with its occlusions and outliers filled: `solver.solve` in
/// both directions, `forward_backward_check`, `fill_inconsistent` with `t`'s depth.  Twice the
/// solver's cost; the check and the fill add about 15 % of one `balanced` solve
/// (kintraj_bench_flow, part/occlusion_check_and_fill; docs/scene_flow.md, "Occlusions").  `Solver`: anything with
/// `scene_flow_field solve(const rgbd_frame&, const rgbd_frame&)`, e.g. `make_solver(p)`.
template <class Solver>
  requires requires(Solver& s, const rgbd_frame& f) {
    { s.solve(f, f) } -> std::convertible_to<scene_flow_field>;
  }
occlusion_filled_flow solve_with_occlusion_fill(Solver& solver, const rgbd_frame& t, const rgbd_frame& t1,
                                                const consistency_params& check = {},
                                                const occlusion_fill_params& fill = {}) {
  scene_flow_field fwd = solver.solve(t, t1);
  const scene_flow_field bwd = solver.solve(t1, t);
  occlusion_filled_flow out;
  out.inconsistent = forward_backward_check(fwd, t, bwd, t1, check);
  out.flow = fill_inconsistent(fwd, out.inconsistent, t.depth_m, fill);
  return out;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_OCCLUSION_HPP
