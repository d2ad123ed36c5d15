#ifndef KINTRAJ_DETAIL_OPENMP_HPP
#define KINTRAJ_DETAIL_OPENMP_HPP

/// \file
/// OpenMP loop pragmas that vanish without OpenMP (so -Wunknown-pragmas never fires).
/// `KINTRAJ_OMP_PARALLEL_FOR_IF(cond)`: parallel only when `cond` holds, so small pyramid
/// levels, where waking the thread team costs more than the loop, run serially.

#define KINTRAJ_DETAIL_PRAGMA(x) _Pragma(#x)

#if defined(_OPENMP)
#define KINTRAJ_OMP_PARALLEL_FOR _Pragma("omp parallel for schedule(static)")
#define KINTRAJ_OMP_PARALLEL_FOR_IF(cond) KINTRAJ_DETAIL_PRAGMA(omp parallel for schedule(static) if (cond))
#else
#define KINTRAJ_OMP_PARALLEL_FOR
#define KINTRAJ_OMP_PARALLEL_FOR_IF(cond)
#endif

namespace kintraj::detail {
/// Pixels below which a per-row loop is not worth a thread team.
inline constexpr long omp_min_pixels = 32768;
}  // namespace kintraj::detail

#endif  // KINTRAJ_DETAIL_OPENMP_HPP
