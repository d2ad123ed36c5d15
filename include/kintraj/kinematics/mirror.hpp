#ifndef KINTRAJ_KINEMATICS_MIRROR_HPP
#define KINTRAJ_KINEMATICS_MIRROR_HPP

/// \file
/// The mirror image of trajectories (`mirror_x`: the reflection x -> -x through the camera's
/// y-z plane, what a left-handed person performing a right-handed gesture looks like) and the
/// sign pattern a mirror-symmetric feature takes under it (`mirror_parity`, the concepts
/// `MirrorSymmetricSeries` and `MirrorSymmetricFeature` of kinematics/concepts.hpp).  A
/// classifier can then learn both hands from right-handed examples without tracking anything
/// twice: the descriptors of mirrored tracks are the descriptors times the parity
/// (learn::classifier_params::mirror; docs/learning.md, "Mirror copies").

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/trajectory.hpp"
#include "kintraj/kinematics/concepts.hpp"

namespace kintraj::kinematics {

/// `t` reflected through the y-z plane: every point's x negated.  The image positions are
/// dropped (`pixels` empty: mirroring them needs the camera), which `trajectory` allows.
inline trajectory mirror_x(trajectory t) {
  for (auto& p : t.points) p.x() = -p.x();
  t.pixels.clear();
  return t;
}

/// `mirror_x` of each trajectory, in order.
inline std::vector<trajectory> mirror_x(std::vector<trajectory> ts) {
  for (auto& t : ts) t = mirror_x(std::move(t));
  return ts;
}

/// The parity of a mirror-symmetric feature `F` as a dynamic vector (F::dimension entries of
/// +1 or -1): f(mirror_x(t)) = mirror_parity<F>().cwiseProduct(f(t)).
template <MirrorSymmetricFeature F>
Eigen::VectorXd mirror_parity() {
  return Eigen::VectorXd(F::mirror_parity());
}

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_MIRROR_HPP
