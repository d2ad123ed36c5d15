#ifndef KINTRAJ_OPENCV_THREADS_HPP
#define KINTRAJ_OPENCV_THREADS_HPP

/// \file
/// One thread pool for kintraj and OpenCV: OpenCV's parallel loops (`cv::parallel_for_`: DIS,
/// resize, SIFT, the DIS start of the `realtime` preset, ...) on OpenMP's threads, the team the
/// solver, the tracker and the pyramids already run on, instead of OpenCV's own pool (TBB in
/// Debian's build).

#if defined(_OPENMP)
#include <memory>

#include <omp.h>
#include <opencv2/core.hpp>
#include <opencv2/core/parallel/backend/parallel_for.openmp.hpp>
#endif

namespace kintraj {

/// Makes OpenCV run its parallel loops on OpenMP's threads; returns true if it did, false
/// where the code is built without OpenMP (nothing changes then).
///
/// Why: two thread pools on few cores wait for each other.  OpenMP's threads spin for a while
/// at the end of each parallel region, so an OpenCV call right after one finds the other core
/// busy and its workers get no time; OpenCV's workers spin likewise before the solver's next
/// region.  On 2 cores the DIS start of a 320x240 `realtime` solve took 2.0 ms inside the
/// solve against 1.2 ms alone, and the whole solve 4.0 against 3.4 ms with one pool
/// (docs/performance.md, "One thread pool").
///
/// Process-wide, so an application's choice: call it once at the start of `main`, before other
/// OpenCV calls and before starting threads (OpenCV's rule for
/// `cv::parallel::setParallelForBackend`).  Every kintraj program does (examples/common/cli.hpp).
/// Laws (tests/opencv/threads.cpp): afterwards a `cv::parallel_for_` body runs inside an
/// OpenMP parallel region; `cv::getNumThreads()` is OpenMP's thread count, and
/// `cv::setNumThreads(n)` still sets it for OpenCV's loops; OpenCV's results are unchanged
/// (its loops split the work by the same thread count), so the solver's flow is bit for bit
/// the same.  An OpenCV call made from inside a parallel region (the solver's per-plane
/// resizes, the median's bands) runs on its calling thread: OpenMP's nesting is off by default.
/// Not with `OMP_WAIT_POLICY=passive`: every OpenCV loop then wakes sleeping threads, and DIS
/// took 3x as long; keep OpenCV's own pool there.
inline bool run_opencv_on_openmp() {
#if defined(_OPENMP)
  cv::parallel::setParallelForBackend(std::make_shared<cv::parallel::openmp::ParallelForBackend>());
  return true;
#else
  return false;
#endif
}

}  // namespace kintraj

#endif  // KINTRAJ_OPENCV_THREADS_HPP
