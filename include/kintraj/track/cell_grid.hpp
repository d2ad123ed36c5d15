#ifndef KINTRAJ_TRACK_CELL_GRID_HPP
#define KINTRAJ_TRACK_CELL_GRID_HPP

/// \file
/// `cell_grid`: the W x W pixel cells of dense sampling and which of them a live
/// track occupies (Wang et al. 2011, Sec. 2.1: "sampled on a grid spaced by W pixels").

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"

namespace kintraj::track {

/// The image cut into cells of `stride x stride` pixels; cell (i, j) covers pixels
/// x in [i W, (i+1) W), y in [j W, (j+1) W).  The last column / row of cells may be
/// partial.  Each cell holds a count of the live tracks whose current pixel lies in it.
/// Invariant: `cols() == ceil(width / W)`, `rows() == ceil(height / W)`.
class cell_grid {
 public:
  cell_grid() = default;
  /// Throws `invalid_argument` unless stride >= 1 and the image size is >= 0.
  cell_grid(int width, int height, int stride) : width_(width), height_(height), stride_(stride) {
    if (stride < 1) throw invalid_argument("cell_grid: stride must be >= 1, got " + std::to_string(stride));
    if (width < 0 || height < 0)
      throw invalid_argument("cell_grid: negative image size " + std::to_string(width) + "x" + std::to_string(height));
    cols_ = (width + stride - 1) / stride;
    rows_ = (height + stride - 1) / stride;
    count_.assign(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0);
  }

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  int stride() const noexcept { return stride_; }
  int cols() const noexcept { return cols_; }
  int rows() const noexcept { return rows_; }
  std::size_t cell_count() const noexcept { return count_.size(); }

  /// The flat index of the cell holding pixel (u, v) (rounded to the nearest pixel),
  /// or -1 when the pixel is outside the image or not finite.
  std::ptrdiff_t cell_of(double u, double v) const noexcept {
    if (!(std::isfinite(u) && std::isfinite(v))) return -1;
    const long x = std::lround(u), y = std::lround(v);
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return -1;
    return static_cast<std::ptrdiff_t>(y / stride_) * cols_ + static_cast<std::ptrdiff_t>(x / stride_);
  }

  /// Live tracks counted in cell (i, j); precondition 0 <= i < cols(), 0 <= j < rows().
  int count(int i, int j) const noexcept { return count_[static_cast<std::size_t>(j) * cols_ + i]; }
  int count(std::ptrdiff_t cell) const noexcept { return count_[static_cast<std::size_t>(cell)]; }
  bool occupied(int i, int j) const noexcept { return count(i, j) > 0; }

  /// Counts one more track at pixel (u, v); returns its cell, or -1 (nothing counted) outside.
  std::ptrdiff_t mark(double u, double v) noexcept {
    const std::ptrdiff_t c = cell_of(u, v);
    if (c >= 0 && count_[static_cast<std::size_t>(c)] < INT32_MAX) ++count_[static_cast<std::size_t>(c)];
    return c;
  }

  void clear() noexcept { count_.assign(count_.size(), 0); }

 private:
  int width_ = 0, height_ = 0, stride_ = 1, cols_ = 0, rows_ = 0;
  std::vector<std::int32_t> count_;
};

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_CELL_GRID_HPP
