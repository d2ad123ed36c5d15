#ifndef KINTRAJ_BOW_STANDARDISER_HPP
#define KINTRAJ_BOW_STANDARDISER_HPP

/// \file
/// `standardiser`: per-dimension z-scores with statistics of the training set only.

#include <utility>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"

namespace kintraj::bow {

/// z = (x - mean) / scale per dimension; mean and scale (population standard
/// deviation, 1 where it is 0) come from `fit` on training descriptors only.
class standardiser {
 public:
  standardiser() = default;
  /// From stored statistics (model files).  Throws `invalid_argument` on a size mismatch or scale <= 0.
  standardiser(Eigen::RowVectorXd mean, Eigen::RowVectorXd scale) : mean_(std::move(mean)), scale_(std::move(scale)) {
    if (mean_.size() != scale_.size() || !(scale_.array() > 0).all())
      throw invalid_argument("standardiser: mean and scale must have one positive scale per dimension");
  }

  /// Learns mean and scale from the rows of X (at least one row).
  void fit(const Eigen::MatrixXd& X) {
    if (X.rows() == 0) throw invalid_argument("standardiser::fit: no descriptors");
    mean_ = X.colwise().mean();
    scale_ = ((X.rowwise() - mean_).array().square().colwise().sum() / static_cast<double>(X.rows())).sqrt();
    for (Eigen::Index j = 0; j < scale_.size(); ++j)
      if (!(scale_(j) > 1e-12)) scale_(j) = 1;
  }
  /// The standardised rows of X.
  Eigen::MatrixXd transform(const Eigen::MatrixXd& X) const {
    if (X.cols() != mean_.size()) throw invalid_argument("standardiser::transform: dimension mismatch");
    return ((X.rowwise() - mean_).array().rowwise() / scale_.array()).matrix();
  }
  const Eigen::RowVectorXd& mean() const noexcept { return mean_; }
  const Eigen::RowVectorXd& scale() const noexcept { return scale_; }

 private:
  Eigen::RowVectorXd mean_, scale_;
};

}  // namespace kintraj::bow

#endif  // KINTRAJ_BOW_STANDARDISER_HPP
