#ifndef KINTRAJ_BOW_ENCODING_HPP
#define KINTRAJ_BOW_ENCODING_HPP

/// \file
/// Bag-of-words histograms: hard assignment (one vote per descriptor) and soft
/// assignment (kernel codebook, van Gemert et al. 2010), both L1-normalised.

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "kintraj/bow/concepts.hpp"
#include "kintraj/core/error.hpp"

namespace kintraj::bow {

/// How a video's descriptors become one vector: a histogram of words (hard: one vote per
/// descriptor; soft: kernel-codebook weights) or a Fisher vector of a Gaussian mixture
/// (bow/fisher.hpp).
enum class assignment { hard, soft, fisher };

/// The name of `a` ("hard", "soft", "fisher"), as `--encoding`, reports and model files spell it.
inline const char* to_string(assignment a) noexcept {
  return a == assignment::soft ? "soft" : a == assignment::fisher ? "fisher" : "hard";
}

/// The assignment named `s` ("hard", "soft", "fisher"); throws `invalid_argument` on another name.
inline assignment assignment_from_string(const std::string& s) {
  if (s == "hard") return assignment::hard;
  if (s == "soft") return assignment::soft;
  if (s == "fisher") return assignment::fisher;
  throw invalid_argument("unknown encoding '" + s + "' (expected hard, soft or fisher)");
}

/// h_j = #{i : encode(x_i) = j} / n over the rows x_i of X; sums to 1.  No rows:
/// the zero histogram (a video without usable trajectories).
template <Codebook C>
Eigen::VectorXd hard_histogram(const C& codebook, const Eigen::MatrixXd& X) {
  Eigen::VectorXd h = Eigen::VectorXd::Zero(codebook.size());
  if (X.rows() == 0) return h;
  if constexpr (requires { codebook.encode_all(X); }) {
    for (int w : codebook.encode_all(X)) h(w) += 1;
  } else {
    for (Eigen::Index i = 0; i < X.rows(); ++i) h(codebook.encode(Eigen::RowVectorXd(X.row(i)))) += 1;
  }
  return h / static_cast<double>(X.rows());
}

/// Kernel-codebook histogram: descriptor i gives word j the weight
///   w_ij = exp(-d_ij^2 / (2 sigma^2)) / sum_l exp(-d_il^2 / (2 sigma^2)),
/// (d = distance in descriptor units), and h = sum_i w_i / n sums to 1.  sigma -> 0
/// gives `hard_histogram`.  No rows: the zero histogram.
template <MetricCodebook C>
Eigen::VectorXd soft_histogram(const C& codebook, const Eigen::MatrixXd& X, double sigma) {
  if (!(sigma > 0)) throw invalid_argument("soft_histogram: sigma must be > 0");
  Eigen::VectorXd h = Eigen::VectorXd::Zero(codebook.size());
  if (X.rows() == 0) return h;
  const Eigen::MatrixXd D = codebook.squared_distances(X);
  for (Eigen::Index i = 0; i < D.rows(); ++i) {
    const double m = D.row(i).minCoeff();  // shift for stability: the nearest word has weight exp(0)
    const Eigen::RowVectorXd w = (-(D.row(i).array() - m) / (2 * sigma * sigma)).exp();
    h += (w / w.sum()).transpose();
  }
  return h / static_cast<double>(X.rows());
}

}  // namespace kintraj::bow

#endif  // KINTRAJ_BOW_ENCODING_HPP
