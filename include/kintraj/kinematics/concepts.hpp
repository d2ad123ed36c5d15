#ifndef KINTRAJ_KINEMATICS_CONCEPTS_HPP
#define KINTRAJ_KINEMATICS_CONCEPTS_HPP

/// \file
/// The two concept families of the kinematics stage: a `KinematicSeries` turns a
/// trajectory into a series of per-sample scalars (speed per frame, curvature per
/// arc-length step, ...); a `KinematicFeature` turns it into a fixed-length vector
/// (the statistics of a series, or a concatenation of features: a descriptor).

#include <concepts>
#include <cstddef>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/trajectory.hpp"

namespace kintraj::kinematics {

/// Per-sample values of one kinematic quantity along a trajectory.  `values` holds
/// the valid samples only; `invalid` counts the samples where the quantity is
/// undefined (e.g. torsion of nearly collinear points), excluded from `values`.
struct feature_series {
  std::vector<double> values;
  std::size_t invalid = 0;
};

/// A per-sample kinematic quantity: `s(t)` returns the series of a trajectory.
/// Laws (tests/kinematics/): every value is finite; the series of a rigidly moved
/// trajectory (rotation + translation) equals the original one.
template <class S>
concept KinematicSeries = std::copy_constructible<S> && requires(const S& s, const trajectory& t) {
  { S::name } -> std::convertible_to<std::string_view>;
  { s(t) } -> std::same_as<feature_series>;
};

/// A fixed-length kinematic description of a trajectory: `f(t)` has
/// `F::dimension` finite entries for every trajectory of at least `F::min_points`
/// points (fewer points: `f(t)` is still finite, by the model's documented rule).
template <class F>
concept KinematicFeature = std::copy_constructible<F> && requires(const F& f, const trajectory& t) {
  { F::dimension } -> std::convertible_to<int>;
  { F::min_points } -> std::convertible_to<int>;
  { f(t) } -> std::convertible_to<Eigen::VectorXd>;
};

/// A `KinematicSeries` that a mirror leaves unchanged or negates: `S::mirror_sign` is +1 for
/// a true scalar (speed, velocity angle, curvature) and -1 for a pseudo-scalar (torsion, whose
/// sign is the handedness of the curve).  Law (tests/kinematics/mirror.cpp): the values of
/// `s(mirror_x(t))` (kinematics/mirror.hpp) are `S::mirror_sign` times those of `s(t)`, in
/// the same order, and as many samples are invalid.
template <class S>
concept MirrorSymmetricSeries = KinematicSeries<S> && requires {
  { S::mirror_sign } -> std::convertible_to<int>;
};

/// A `KinematicFeature` whose value on the mirror image of a trajectory is a sign pattern of
/// its value: `F::mirror_parity()` has `F::dimension` entries, each +1 or -1.  Law
/// (tests/kinematics/mirror.cpp): f(mirror_x(t)) = F::mirror_parity() .* f(t) for every t.
template <class F>
concept MirrorSymmetricFeature = KinematicFeature<F> && requires {
  { F::mirror_parity() } -> std::convertible_to<Eigen::VectorXd>;
};

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_CONCEPTS_HPP
