#ifndef KINTRAJ_DETAIL_OPENMP_HPP
#define KINTRAJ_DETAIL_OPENMP_HPP

/// \file
/// OpenMP loop pragmas that vanish without OpenMP (so -Wunknown-pragmas never fires).
/// `KINTRAJ_OMP_PARALLEL_FOR_IF(cond)`: parallel only when `cond` holds, so small pyramid
/// levels, where waking the thread team costs more than the loop, run serially.
/// `KINTRAJ_OMP_PARALLEL_FOR_DYNAMIC_IF(cond)`: the same with one iteration at a time handed to
/// the next free thread (a few unequal jobs); `..._DYNAMIC2_IF`: two at a time (rows whose
/// cost varies, e.g. with the pixels that have depth).
/// `KINTRAJ_OMP_PARALLEL_IF(cond)` opens one region for several `KINTRAJ_OMP_FOR` loops
/// (orphaned work-sharing: outside a region they run serially), so a sequence of dependent
/// passes pays a barrier per pass instead of a thread-team start per pass.
/// `KINTRAJ_OMP(clauses)`: any other OpenMP directive, e.g.
/// `KINTRAJ_OMP(parallel for schedule(dynamic, 8))`; nothing without OpenMP.

#define KINTRAJ_DETAIL_PRAGMA(x) _Pragma(#x)

#if defined(_OPENMP)
#define KINTRAJ_OMP_PARALLEL_FOR _Pragma("omp parallel for schedule(static)")
#define KINTRAJ_OMP_PARALLEL_FOR_IF(cond) KINTRAJ_DETAIL_PRAGMA(omp parallel for schedule(static) if (cond))
#define KINTRAJ_OMP_PARALLEL_FOR_DYNAMIC_IF(cond) KINTRAJ_DETAIL_PRAGMA(omp parallel for schedule(dynamic, 1) if (cond))
#define KINTRAJ_OMP_PARALLEL_FOR_DYNAMIC2_IF(cond) KINTRAJ_DETAIL_PRAGMA(omp parallel for schedule(dynamic, 2) if (cond))
#define KINTRAJ_OMP_PARALLEL_IF(cond) KINTRAJ_DETAIL_PRAGMA(omp parallel if (cond))
#define KINTRAJ_OMP_FOR _Pragma("omp for schedule(static)")
#define KINTRAJ_OMP(...) KINTRAJ_DETAIL_PRAGMA(omp __VA_ARGS__)
#else
#define KINTRAJ_OMP(...)
#define KINTRAJ_OMP_PARALLEL_IF(cond)
#define KINTRAJ_OMP_FOR
#define KINTRAJ_OMP_PARALLEL_FOR
#define KINTRAJ_OMP_PARALLEL_FOR_IF(cond)
#define KINTRAJ_OMP_PARALLEL_FOR_DYNAMIC_IF(cond)
#define KINTRAJ_OMP_PARALLEL_FOR_DYNAMIC2_IF(cond)
#endif

#include <cstddef>
#include <exception>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace kintraj::detail {

/// Runs `f()` and `g()`, on two OpenMP threads when more than one is available (else one
/// after the other), and rethrows the first exception either threw once both are done.
/// For two independent, internally serial-ish jobs (e.g. SIFT on each of two frames).
template <class F, class G>
void parallel_invoke(F&& f, G&& g) {
  std::exception_ptr ef, eg;
  auto run = [](auto& job, std::exception_ptr& e) {
    try {
      job();
    } catch (...) {
      e = std::current_exception();
    }
  };
#if defined(_OPENMP)
  if (omp_get_max_threads() > 1 && !omp_in_parallel()) {
#pragma omp parallel num_threads(2)
    {
      // Thread 0 runs f, thread 1 runs g; a team of one (the runtime may give fewer
      // threads) runs both.
      const int id = omp_get_thread_num();
      if (id == 0) run(f, ef);
      if (id == 1 || omp_get_num_threads() == 1) run(g, eg);
    }
  } else {
    run(f, ef);
    run(g, eg);
  }
#else
  run(f, ef);
  run(g, eg);
#endif
  if (ef) std::rethrow_exception(ef);
  if (eg) std::rethrow_exception(eg);
}

/// Runs `job(0)`, ..., `job(n - 1)`, a few unequal independent jobs, handed one at a time
/// to the next free OpenMP thread when `parallel` holds (else in order on this thread), and
/// rethrows the first exception (lowest index) once all are done.
template <class Job>
void parallel_jobs(int n, bool parallel, Job&& job) {
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(n > 0 ? n : 0));
  KINTRAJ_OMP_PARALLEL_FOR_DYNAMIC_IF(parallel)
  for (int j = 0; j < n; ++j) {
    try {
      job(j);
    } catch (...) {
      failed[static_cast<std::size_t>(j)] = std::current_exception();
    }
  }
  for (auto& e : failed)
    if (e) std::rethrow_exception(e);
}

/// Pixels below which a loop of heavy per-pixel work (the solver's linearisation, its IRLS
/// iterations: tens of floating-point operations and several planes per pixel) is not worth
/// a thread team.  Define KINTRAJ_OMP_MIN_PIXELS to change it (docs/performance.md has the
/// measurements: 4,096 lets the quarter-size level of a 320x240 solve, 80x60, run on two
/// threads; 16,384 left it serial).
#ifdef KINTRAJ_OMP_MIN_PIXELS
inline constexpr long omp_min_pixels = KINTRAJ_OMP_MIN_PIXELS;
#else
inline constexpr long omp_min_pixels = 4096;
#endif
/// The same for light streaming loops (finite differences, masks, the banded median: a few
/// operations per pixel), whose time at a few thousand pixels is below a team's cost.
#ifdef KINTRAJ_OMP_MIN_PIXELS_LIGHT
inline constexpr long omp_min_pixels_light = KINTRAJ_OMP_MIN_PIXELS_LIGHT;
#else
inline constexpr long omp_min_pixels_light = 16384;
#endif
}  // namespace kintraj::detail

#endif  // KINTRAJ_DETAIL_OPENMP_HPP
