#ifndef KINTRAJ_BENCHMARKS_OPENCV_POOL_HPP
#define KINTRAJ_BENCHMARKS_OPENCV_POOL_HPP

// The benchmarks' choice of thread pool for OpenCV's parallel loops, made first in `main`:
// by default OpenMP's threads, as every kintraj program runs (kintraj::run_opencv_on_openmp);
// `--opencv_pool=own` keeps OpenCV's own pool (TBB in Debian's build) to measure the
// difference.  The flag is taken out of argv before Google Benchmark reads it.

#include <cstdio>
#include <cstring>

#include <kintraj/opencv/threads.hpp>

namespace kintraj_bench {

/// Returns "openmp" or "own" (what the run measured: written into the benchmark context).
inline const char* choose_opencv_pool(int& argc, char** argv) {
  bool own = false;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--opencv_pool=own") == 0) {
      own = true;
    } else if (std::strcmp(argv[i], "--opencv_pool=openmp") == 0) {
      own = false;
    } else if (std::strncmp(argv[i], "--opencv_pool", 13) == 0) {
      std::fprintf(stderr, "%s: --opencv_pool takes 'openmp' or 'own', not '%s'\n", argv[0], argv[i]);
      return nullptr;
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  if (own || !kintraj::run_opencv_on_openmp()) return "own";
  return "openmp";
}

}  // namespace kintraj_bench

#endif  // KINTRAJ_BENCHMARKS_OPENCV_POOL_HPP
