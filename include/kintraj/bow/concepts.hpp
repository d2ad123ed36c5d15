#ifndef KINTRAJ_BOW_CONCEPTS_HPP
#define KINTRAJ_BOW_CONCEPTS_HPP

/// \file
/// The codebook concept of the bag-of-kinematic-words stage.

#include <concepts>

#include <Eigen/Core>

namespace kintraj::bow {

/// A vocabulary of `size()` words over descriptors of `dimension()` entries, learnt
/// by `fit(X)` from the rows of X.
/// Laws (tests/bow/kmeans.cpp checks them for `kmeans_codebook`): after a fit,
/// 0 <= encode(x) < size(); encode(word centre i) == i; a seeded fit is
/// deterministic (same X and parameters give the same words).
template <class C>
concept Codebook = std::copy_constructible<C> &&
    requires(C& c, const C& cc, const Eigen::MatrixXd& X, const Eigen::RowVectorXd& x) {
      c.fit(X);
      { cc.size() } -> std::convertible_to<int>;
      { cc.dimension() } -> std::convertible_to<int>;
      { cc.encode(x) } -> std::convertible_to<int>;
    };

/// A codebook that also gives every descriptor's squared distance to every word
/// (rows of X x words), enabling soft assignment.
template <class C>
concept MetricCodebook = Codebook<C> && requires(const C& cc, const Eigen::MatrixXd& X) {
  { cc.squared_distances(X) } -> std::convertible_to<Eigen::MatrixXd>;
};

}  // namespace kintraj::bow

#endif  // KINTRAJ_BOW_CONCEPTS_HPP
