#include "kintraj/opencv/threads.hpp"

#include <atomic>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/parallel/parallel_backend.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/flow/scene_flow_solver.hpp"
#include "kintraj/opencv/convert.hpp"
#include "reliability/compare.hpp"

// ctest runs every TEST_CASE in a process of its own, so the process-wide switch of one test
// does not reach the others; each test measures the default pool first where it compares.

#if defined(_OPENMP)
namespace {
/// A 320x240 textured plane 1.2-1.8 m away and the same plane 2.5 px to the right and 1 cm
/// nearer: enough texture and size for the realtime preset's DIS start (level 1 >= 128 px).
std::pair<kintraj::rgbd_frame, kintraj::rgbd_frame> textured_pair() {
  const int w = 320, h = 240;
  cv::Mat noise(h, w, CV_32F);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0.f, 1.f);
  cv::Mat tex;
  cv::GaussianBlur(noise, tex, cv::Size(0, 0), 2.0);
  cv::normalize(tex, tex, 0.05, 0.95, cv::NORM_MINMAX);
  cv::Mat moved;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 2.5, 0, 1, 0);
  cv::warpAffine(tex, moved, shift, tex.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const kintraj::pinhole_camera cam{262.5, 262.5, 159.5, 119.5};
  // Depth: a plane slanted along x, 1.2 m at the left edge, 1.8 m at the right.
  cv::Mat ramp(h, w, CV_32F);
  for (int x = 0; x < w; ++x) ramp.col(x).setTo(1.2 + 0.6 * x / w);
  auto frame = [&](const cv::Mat& intensity, float dz) {
    kintraj::rgbd_frame f;
    f.camera = cam;
    f.intensity = kintraj::to_image<float>(intensity);
    f.depth_m = kintraj::to_image<float>(cv::Mat(ramp - dz));
    return f;
  };
  return {frame(tex, 0.f), frame(moved, 0.01f)};
}
}  // namespace

TEST_CASE("run_opencv_on_openmp: OpenCV's parallel loops run inside an OpenMP parallel region", "[opencv]") {
  std::atomic<int> outside{0}, inside{0};
  auto count = [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) (omp_get_level() > 0 ? inside : outside)++;
  };
  cv::parallel_for_(cv::Range(0, 64), count, 16);
  const int before_outside = outside.load();
  REQUIRE(kintraj::run_opencv_on_openmp());
  outside = 0;
  inside = 0;
  cv::parallel_for_(cv::Range(0, 64), count, 16);
  CHECK(inside.load() == 64);
  CHECK(outside.load() == 0);
  // OpenCV's own pool ran the same loop outside any OpenMP region.
  CHECK(before_outside == 64);
}

TEST_CASE("run_opencv_on_openmp: the thread count is OpenMP's and cv::setNumThreads still sets it", "[opencv]") {
  REQUIRE(kintraj::run_opencv_on_openmp());
  CHECK(cv::getNumThreads() == omp_get_max_threads());
  std::atomic<int> widest{0};
  auto team = [&](const cv::Range&) {
    int n = omp_get_num_threads(), seen = widest.load();
    while (n > seen && !widest.compare_exchange_weak(seen, n)) {
    }
  };
  cv::setNumThreads(1);
  CHECK(cv::getNumThreads() == 1);
  cv::parallel_for_(cv::Range(0, 64), team, 16);
  CHECK(widest.load() == 1);
  if (omp_get_max_threads() > 1) {
    cv::setNumThreads(2);
    widest = 0;
    cv::parallel_for_(cv::Range(0, 64), team, 16);
    CHECK(widest.load() == 2);
  }
}

TEST_CASE("run_opencv_on_openmp: DIS flow and the realtime solve are bit for bit those of OpenCV's own pool",
          "[opencv]") {
  namespace kf = kintraj::flow;
  const auto [t, t1] = textured_pair();
  cv::Mat a, b;
  kintraj::as_mat(t.intensity).convertTo(a, CV_8U, 255.0);
  kintraj::as_mat(t1.intensity).convertTo(b, CV_8U, 255.0);
  auto solve = [&, &t = t, &t1 = t1] {
    kf::scene_flow_solver<kf::default_energy> s(kf::make_default_energy(kf::preset::realtime),
                                                kf::parameters_for(kf::preset::realtime));
    return s.solve(t, t1);
  };
  cv::Mat dis_own, dis_omp;
  cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM)->calc(a, b, dis_own);
  const auto own = solve();
  REQUIRE(kintraj::run_opencv_on_openmp());
  cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM)->calc(a, b, dis_omp);
  const auto omp = solve();
  REQUIRE(dis_own.size() == dis_omp.size());
  CHECK(cv::norm(dis_own, dis_omp, cv::NORM_INF) == 0.0);
  // The DIS start was taken (the plane moved 2.5 px: the solve recovers it), and is unchanged.
  const float u = static_cast<float>(cv::mean(dis_own)[0]);
  CHECK(u == Approx(2.5f).margin(0.3f));
  CHECK(kintraj::reliability::bit_identical(own.vx, omp.vx));
  CHECK(kintraj::reliability::bit_identical(own.vy, omp.vy));
  CHECK(kintraj::reliability::bit_identical(own.vz, omp.vz));
}
#else
TEST_CASE("run_opencv_on_openmp without OpenMP changes nothing", "[opencv]") {
  const int n = cv::getNumThreads();
  CHECK_FALSE(kintraj::run_opencv_on_openmp());
  CHECK(cv::getNumThreads() == n);
}
#endif
