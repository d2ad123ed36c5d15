#ifndef KINTRAJ_DETAIL_OPENMP_HPP
#define KINTRAJ_DETAIL_OPENMP_HPP

/// \file
/// `KINTRAJ_OMP_PARALLEL_FOR`: `#pragma omp parallel for schedule(static)` where OpenMP is
/// enabled, nothing otherwise (so -Wunknown-pragmas never fires).

#if defined(_OPENMP)
#define KINTRAJ_OMP_PARALLEL_FOR _Pragma("omp parallel for schedule(static)")
#else
#define KINTRAJ_OMP_PARALLEL_FOR
#endif

#endif  // KINTRAJ_DETAIL_OPENMP_HPP
