#ifndef KINTRAJ_TRACK_GRID_SAMPLING_HPP
#define KINTRAJ_TRACK_GRID_SAMPLING_HPP

/// \file
/// `grid_sampling`: Wang's dense sampling on a W-pixel grid, restricted to pixels
/// with depth (and optionally with image structure).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/track/cell_grid.hpp"
#include "kintraj/track/concepts.hpp"

namespace kintraj::track {

/// Dense sampling on a grid of `stride_px` pixels (Wang et al. 2011, Sec. 2.1).
///
/// One candidate per cell, at its centre (iW + W/2, jW + W/2), clamped into the image
/// for the partial cells of the last column / row.  A candidate becomes a seed when its
/// cell is free, its depth is measured (finite, > 0), and, when `min_eigen_quality > 0`,
/// its structure is high enough: the smaller eigenvalue of the intensity's structure
/// tensor, lambda_min(x) (cv::cornerMinEigenVal, block `eigen_block`, Sobel aperture 3),
/// satisfies lambda_min(x) > min_eigen_quality * max_x' lambda_min(x') (Wang 2011, Eq. 2 and
/// its threshold T = 0.001 max).  Seeds come in raster order of cells.
struct grid_sampling {
  int stride_px = 5;                ///< W, pixels (Wang's code: 5)
  double min_eigen_quality = 0.001; ///< relative structure threshold; 0 turns the test off
  int eigen_block = 3;              ///< neighbourhood of the structure tensor, pixels (Wang: 3)

  int stride() const noexcept { return stride_px; }

  /// The seeds of `f` in the cells `occupied` leaves free.  Throws `invalid_argument`
  /// when the grid does not match the frame or a parameter is out of range.
  std::vector<Eigen::Vector2f> seed(const rgbd_frame& f, const cell_grid& occupied) const {
    if (stride_px < 1) throw invalid_argument("grid_sampling: stride must be >= 1, got " + std::to_string(stride_px));
    if (!(min_eigen_quality >= 0 && min_eigen_quality < 1))
      throw invalid_argument("grid_sampling: min_eigen_quality must be in [0, 1)");
    if (occupied.width() != f.width() || occupied.height() != f.height() || occupied.stride() != stride_px)
      throw invalid_argument("grid_sampling: the cell grid does not match the frame size or stride");
    if (!f.depth_m.same_size(f.intensity)) throw invalid_argument("grid_sampling: depth and intensity sizes differ");

    std::vector<Eigen::Vector2f> seeds;
    if (f.width() == 0 || f.height() == 0) return seeds;

    cv::Mat eig;
    float threshold = 0.f;
    const bool use_structure = min_eigen_quality > 0;
    if (use_structure) {
      if (eigen_block < 2) throw invalid_argument("grid_sampling: eigen_block must be >= 2");
      cv::cornerMinEigenVal(as_mat(f.intensity), eig, eigen_block, 3, cv::BORDER_DEFAULT);
      double max_eig = 0;
      cv::minMaxLoc(eig, nullptr, &max_eig);
      threshold = static_cast<float>(min_eigen_quality * max_eig);
    }

    const int half = stride_px / 2;
    for (int j = 0; j < occupied.rows(); ++j) {
      const int y = std::min(j * stride_px + half, f.height() - 1);
      for (int i = 0; i < occupied.cols(); ++i) {
        if (occupied.occupied(i, j)) continue;
        const int x = std::min(i * stride_px + half, f.width() - 1);
        const float z = f.depth_m(x, y);
        if (!(std::isfinite(z) && z > 0)) continue;
        if (use_structure && !(eig.at<float>(y, x) > threshold)) continue;
        seeds.emplace_back(static_cast<float>(x), static_cast<float>(y));
      }
    }
    return seeds;
  }
};

static_assert(SamplingPolicy<grid_sampling>);

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_GRID_SAMPLING_HPP
