#ifndef KINTRAJ_OPENCV_MEDIAN_BLUR_HPP
#define KINTRAJ_OPENCV_MEDIAN_BLUR_HPP

/// \file
/// cv::medianBlur of a float image in horizontal bands on the OpenMP threads: OpenCV 4.6 runs
/// its float median (3x3, 5x5) on one thread, which made it the solver's largest serial part.

#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/detail/openmp.hpp"
#include "kintraj/opencv/convert.hpp"

namespace kintraj {

/// dst = cv::medianBlur(src, ksize) for ksize 3 or 5 (replicated borders), bit for bit:
/// each band is filtered with `ksize / 2` extra rows of its neighbours, so every output row
/// sees the same window as in one call over the whole image.  Bands = the OpenMP threads
/// (one band, i.e. one plain call, inside a parallel region or below `detail::omp_min_pixels`
/// pixels for ksize 5, `detail::omp_min_pixels_light` for the cheaper ksize 3).  `dst` is
/// resized to `src`'s size and must not be `src`.
inline void median_blur(const image<float>& src, image<float>& dst, int ksize) {
  if (ksize != 3 && ksize != 5) throw invalid_argument("median_blur: ksize must be 3 or 5");
  if (&src == &dst) throw invalid_argument("median_blur: dst must not be src");
  const int w = src.width(), h = src.height(), r = ksize / 2;
  if (dst.width() != w || dst.height() != h) dst = image<float>(w, h);
  const cv::Mat s = as_mat(src);
  cv::Mat d = as_mat(dst);
  int bands = 1;
#if defined(_OPENMP)
  const long min_pixels = ksize == 5 ? detail::omp_min_pixels : detail::omp_min_pixels_light;
  if (static_cast<long>(w) * h >= min_pixels && !omp_in_parallel())
    bands = std::clamp(omp_get_max_threads(), 1, std::max(1, h / (4 * ksize)));
#endif
  if (bands == 1) {
    cv::medianBlur(s, d, ksize);
    return;
  }
  KINTRAJ_OMP_PARALLEL_FOR
  for (int b = 0; b < bands; ++b) {
    const int y0 = h * b / bands, y1 = h * (b + 1) / bands;
    const int e0 = std::max(y0 - r, 0), e1 = std::min(y1 + r, h);
    const cv::Mat band = s.rowRange(e0, e1).clone();  // own buffer: borders replicate within it
    cv::Mat out;
    cv::medianBlur(band, out, ksize);
    out.rowRange(y0 - e0, y1 - e0).copyTo(d.rowRange(y0, y1));
  }
}

}  // namespace kintraj

#endif  // KINTRAJ_OPENCV_MEDIAN_BLUR_HPP
