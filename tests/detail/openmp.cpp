#include "kintraj/detail/openmp.hpp"

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace {
// Each index of 0..n-1 visited by the work-shared loops of one region, twice in a row (two
// passes, like the solver's red-black sweeps): counts must come out exactly 2 everywhere.
std::vector<int> visit_twice(int n, bool parallel) {
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  KINTRAJ_OMP_PARALLEL_IF(parallel)
  {
    for (int pass = 0; pass < 2; ++pass) {
      KINTRAJ_OMP_FOR
      for (int i = 0; i < n; ++i) ++count[static_cast<std::size_t>(i)];
    }
  }
  return count;
}
}  // namespace

TEST_CASE("work-shared loops in one region visit every index once per pass, parallel or not", "[detail]") {
  for (const bool parallel : {true, false}) {
    const auto c = visit_twice(1001, parallel);
    for (const int v : c) REQUIRE(v == 2);
  }
}

TEST_CASE("parallel_invoke runs both jobs", "[detail]") {
  std::atomic<int> a{0}, b{0};
  kintraj::detail::parallel_invoke([&] { a = 1; }, [&] { b = 2; });
  CHECK(a == 1);
  CHECK(b == 2);
#if defined(_OPENMP)
  if (omp_get_max_threads() > 1) {
    // With two threads available the jobs run on two threads of one team.
    int ta = -1, tb = -1;
    kintraj::detail::parallel_invoke([&] { ta = omp_get_thread_num(); }, [&] { tb = omp_get_thread_num(); });
    CHECK(ta != tb);
  }
#endif
}

TEST_CASE("parallel_invoke finishes both jobs and rethrows the first job's exception", "[detail]") {
  std::atomic<bool> other_ran{false};
  CHECK_THROWS_WITH(kintraj::detail::parallel_invoke([] { throw std::runtime_error("first"); }, [&] { other_ran = true; }),
                    "first");
  CHECK(other_ran);
  other_ran = false;
  CHECK_THROWS_WITH(kintraj::detail::parallel_invoke([&] { other_ran = true; }, [] { throw std::runtime_error("second"); }),
                    "second");
  CHECK(other_ran);
  CHECK_THROWS_WITH(kintraj::detail::parallel_invoke([] { throw std::runtime_error("first"); },
                                                     [] { throw std::runtime_error("second"); }),
                    "first");
}

TEST_CASE("parallel_jobs runs every job once and rethrows the lowest-index failure after all", "[detail]") {
  for (const bool parallel : {false, true}) {
    std::vector<std::atomic<int>> runs(5);
    kintraj::detail::parallel_jobs(5, parallel, [&](int j) { ++runs[static_cast<std::size_t>(j)]; });
    for (const auto& r : runs) CHECK(r.load() == 1);
    std::vector<std::atomic<int>> again(5);
    try {
      kintraj::detail::parallel_jobs(5, parallel, [&](int j) {
        ++again[static_cast<std::size_t>(j)];
        if (j == 1) throw std::runtime_error("one");
        if (j == 3) throw std::runtime_error("three");
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "one");
    }
    for (const auto& r : again) CHECK(r.load() == 1);  // the others still ran
  }
  kintraj::detail::parallel_jobs(0, true, [](int) { FAIL("no job to run"); });
}
