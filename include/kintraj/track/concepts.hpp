#ifndef KINTRAJ_TRACK_CONCEPTS_HPP
#define KINTRAJ_TRACK_CONCEPTS_HPP

/// \file
/// The three policies a `dense_tracker` is composed of (Wang et al., "Action
/// recognition by dense trajectories", CVPR 2011, Sec. 2, lifted to 3-D through
/// the scene flow as Castillo et al. do): where tracks start (sampling), how a
/// point moves (motion), and when a track stops or is thrown away (pruning).

#include <concepts>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/track/cell_grid.hpp"
#include "kintraj/track/track_step.hpp"

namespace kintraj::track {

/// Where new tracks start in a frame, given the grid cells live tracks occupy.
///   s.stride()       the cell size W in pixels (>= 1); the tracker builds
///                    `cell_grid(frame.width(), frame.height(), s.stride())`;
///   s.seed(f, g)     the pixels (integer coordinates) where tracks start in frame f.
/// Laws (tests/track/grid_sampling.cpp checks them for `grid_sampling`), for g of f's size and stride W:
///   - every seed lies inside f and f.depth_m is finite and > 0 at it (it can be back-projected);
///   - no two seeds lie in the same cell, and no seed lies in a cell with g.occupied(...);
///   - with an empty grid, the number of seeds is at most g.cell_count();
///   - deterministic: the same (f, g) give the same seeds in the same order.
template <class S>
concept SamplingPolicy = std::copy_constructible<S> && requires(const S& s, const rgbd_frame& f, const cell_grid& g) {
  { s.stride() } -> std::convertible_to<int>;
  { s.seed(f, g) } -> std::same_as<std::vector<Eigen::Vector2f>>;
};

/// How a tracked point moves from frame t to frame t+1 through a scene flow.
///   m.displacement(flow, px)  d, the 3-D displacement (metres per frame) of the point seen at
///                             pixel px of frame t, read from `flow` (defined on frame t's pixels);
///                             nullopt where the flow gives none;
///   m.advance(P, d, next)     the track's point and pixel in frame `next` (t+1) after moving P by d.
/// Laws (tests/track/median_flow_motion.cpp):
///   - a flow equal to a constant v around px gives displacement v;
///   - a flow that is NaN around px gives nullopt;
///   - advance(P, d, next).pixel == project(P + d) (Wang 2011, Eq. 1: the point is followed by
///     its displacement, then seen at its projection) when (P + d).z() > 0, else it is not finite;
///   - consistency: project(advance(P, d, next).point) == advance(P, d, next).pixel.
template <class M>
concept MotionPolicy =
    std::copy_constructible<M> && requires(const M& m, const scene_flow_field& flow, const Eigen::Vector2f& px,
                                           const Eigen::Vector3d& p, const rgbd_frame& next) {
      { m.displacement(flow, px) } -> std::same_as<std::optional<Eigen::Vector3d>>;
      { m.advance(p, p, next) } -> std::same_as<track_point>;
    };

/// When a live track stops and whether a finished track is kept.
///   p.max_steps()   L, the number of steps (frames after the first) at which a track is
///                   complete and leaves the tracker; 0 = unbounded;
///   p.check(step)   `stop_reason::none` to go on, else why the step is refused (the track
///                   then ends at its previous point);
///   p.judge(t)      the verdict on a finished trajectory; only `accepted` ones are output.
/// Laws (tests/track/trajectory_pruning.cpp):
///   - check(step) != none when !step.inside or step.observed_depth_m is NaN;
///   - judge is invariant under a rigid motion (rotation and translation) of all t.points;
///   - a trajectory of two or more identical points is never accepted;
///   - max_steps() >= 0.
template <class P>
concept PruningPolicy =
    std::copy_constructible<P> && requires(const P& p, const track_step& step, const trajectory& t) {
      { p.max_steps() } -> std::convertible_to<int>;
      { p.check(step) } -> std::same_as<stop_reason>;
      { p.judge(t) } -> std::same_as<verdict>;
    };

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_CONCEPTS_HPP
