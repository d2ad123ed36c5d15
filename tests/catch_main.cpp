// The Catch2 main of every test executable.
//
// KINTRAJ_TEST_OPENCV_THREADS=N calls cv::setNumThreads(N) before the tests run.  The
// ThreadSanitizer run (scripts/ci-reliability.sh --tsan) sets it to 1: OpenCV's TBB worker
// threads synchronise inside libtbb, which is not TSan-instrumented, so memory that a worker
// allocates and the caller frees is reported as a race that is not one.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include <opencv2/core/utility.hpp>

int main(int argc, char* argv[]) {
  if (const char* n = std::getenv("KINTRAJ_TEST_OPENCV_THREADS")) cv::setNumThreads(std::stoi(n));
  return Catch::Session().run(argc, argv);
}
