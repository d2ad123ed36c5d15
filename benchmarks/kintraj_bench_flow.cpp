// kintraj_bench_flow: scene-flow speed on real Kinect frames (TUM fr2/desk pair), kintraj's
// presets against OpenCV optical-flow peers lifted to 3-D, the solver's parts, the presets on
// 1 and 2 threads (OpenMP and OpenCV), and the machine's memory bandwidth (for the roofline estimate of
// docs/performance.md).
//   cmake --preset bench && cmake --build build/bench -j2 --target kintraj_bench_flow
//   build/bench/benchmarks/kintraj_bench_flow --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#if defined(_OPENMP)
#include <omp.h>
#endif
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <kintraj/kintraj.hpp>

#include "opencv_pool.hpp"

namespace fs = std::filesystem;
namespace kf = kintraj::flow;
using stages = kf::detail::solver_access;  // single solver stages, for the part_ benchmarks

namespace {
struct pair_data {
  kintraj::rgbd_frame t, t1;
};

kintraj::rgbd_frame downscale(const kintraj::rgbd_frame& f, int w, int h) {
  if (f.width() == w && f.height() == h) return f;
  kintraj::rgbd_frame o;
  o.intensity = kf::detail::downsample_intensity(f.intensity, w, h);
  o.depth_m = kf::detail::downsample_depth(f.depth_m, w, h);
  o.camera = f.camera.scaled(static_cast<double>(w) / f.width());
  return o;
}

/// The TUM pair at w x h, or nullopt without the shared data.
const std::optional<pair_data>& frames(int w, int h) {
  static std::optional<pair_data> full = []() -> std::optional<pair_data> {
    const fs::path dir = fs::path(KINTRAJ_DEFAULT_DATA_DIR) / "tum-fr2-desk-pair";
    if (!fs::exists(dir / "rgb1.png")) return std::nullopt;
    const auto cam = kintraj::io::read_camera(dir / "camera.yaml");
    return pair_data{kintraj::io::read_rgbd_frame(dir / "rgb1.png", dir / "depth1.png", cam),
                     kintraj::io::read_rgbd_frame(dir / "rgb2.png", dir / "depth2.png", cam)};
  }();
  static std::optional<pair_data> qvga = full ? std::optional<pair_data>(pair_data{downscale(full->t, 320, 240),
                                                                                   downscale(full->t1, 320, 240)})
                                              : std::nullopt;
  return w == 320 ? qvga : full;
}

#define KINTRAJ_BENCH_FRAMES(state, w, h)                                   \
  const auto& data = frames(w, h);                                           \
  if (!data) {                                                               \
    state.SkipWithError("shared data tum-fr2-desk-pair not found");          \
    return;                                                                  \
  }

/// Sets the thread counts of one benchmark (0 = leave the default) and restores them:
/// OpenMP's (the solver's loops and its parallel jobs: both frames' SIFT, the pyramid's
/// chains) and OpenCV's own pool (cv::SIFT's, resize's and batchDistance's inner loops).
struct thread_scope {
  int omp_before = 0;
  int cv_before = 0;
  thread_scope(int omp, int cv) : cv_before(cv::getNumThreads()) {
#if defined(_OPENMP)
    omp_before = omp_get_max_threads();
    if (omp > 0) omp_set_num_threads(omp);
#endif
    if (cv > 0) cv::setNumThreads(cv);
  }
  ~thread_scope() {
#if defined(_OPENMP)
    omp_set_num_threads(omp_before);
#endif
    cv::setNumThreads(cv_before);
  }
  thread_scope(const thread_scope&) = delete;
  thread_scope& operator=(const thread_scope&) = delete;
};

/// `without_prior`: the preset with solver_parameters::rigid_prior off (the prior's cost is the
/// ratio of the two rows in one run).
void scene_flow(benchmark::State& state, kf::preset p, int w, int h, int threads, int cv_threads, bool without_prior) {
  KINTRAJ_BENCH_FRAMES(state, w, h);
  const thread_scope scope(threads, cv_threads);
  auto params = kf::parameters_for(p);
  if (without_prior) params.rigid_prior = false;
  kf::scene_flow_solver<kf::default_energy> solver(kf::make_default_energy(p), params);
  double pyramid = 0, matching = 0, levels = 0, init = 0;
  for (auto _ : state) {
    auto v = solver.solve(data->t, data->t1);
    benchmark::DoNotOptimize(v.vx.data());
    pyramid += solver.report().pyramid_ms;
    matching += solver.report().matching_ms;
    levels += solver.report().solve_ms;
    init += solver.report().init_ms;
  }
  // Per-stage wall time (ms per solve): pyramids, matching (SIFT), the levels' iterations
  // (which include the DIS start of `realtime`, also shown alone as init_ms).
  const auto n = static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["pyramid_ms"] = pyramid / n;
  state.counters["match_ms"] = matching / n;
  state.counters["levels_ms"] = levels / n;
  state.counters["init_ms"] = init / n;
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

enum class peer { dis_medium, dis_fast, farneback };

void peer_flow(benchmark::State& state, peer which, int w, int h) {
  KINTRAJ_BENCH_FRAMES(state, w, h);
  const cv::Mat a = kintraj::intensity_to_mat8(data->t.intensity), b = kintraj::intensity_to_mat8(data->t1.intensity);
  cv::Ptr<cv::DISOpticalFlow> dis = cv::DISOpticalFlow::create(
      which == peer::dis_fast ? cv::DISOpticalFlow::PRESET_FAST : cv::DISOpticalFlow::PRESET_MEDIUM);
  cv::Mat f;
  for (auto _ : state) {
    if (which == peer::farneback) cv::calcOpticalFlowFarneback(a, b, f, 0.5, 5, 15, 3, 5, 1.2, 0);
    else dis->calc(a, b, f);
    auto v = kf::lift_optical_flow(kintraj::optical_flow_from_mat(f), data->t, data->t1);
    benchmark::DoNotOptimize(v.vx.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void part_pyramid(benchmark::State& state, int w, int h) {
  KINTRAJ_BENCH_FRAMES(state, w, h);
  const auto params = kf::parameters_for(kf::preset::balanced);
  for (auto _ : state) {
    auto levels = kf::build_pyramid(data->t, data->t1, params.pyramid);
    benchmark::DoNotOptimize(levels.data());
  }
}

void part_sift(benchmark::State& state, int w, int h) {
  KINTRAJ_BENCH_FRAMES(state, w, h);
  for (auto _ : state) {
    auto m = kf::sift_matches_3d(data->t, data->t1);
    benchmark::DoNotOptimize(m.data());
  }
}

void part_linearise(benchmark::State& state, int level, int w, int h) {
  KINTRAJ_BENCH_FRAMES(state, w, h);
  auto solver = kf::make_solver(kf::preset::balanced);
  stages::prepare(solver, data->t, data->t1);
  if (level >= static_cast<int>(stages::pyramid(solver).size())) {
    state.SkipWithError("no such level");
    return;
  }
  for (auto _ : state) stages::linearise_level(solver, level);
}

void part_inner_iteration(benchmark::State& state, int level, int w, int h) {
  KINTRAJ_BENCH_FRAMES(state, w, h);
  auto solver = kf::make_solver(kf::preset::balanced);
  stages::prepare(solver, data->t, data->t1);
  if (level >= static_cast<int>(stages::pyramid(solver).size())) {
    state.SkipWithError("no such level");
    return;
  }
  stages::linearise_level(solver, level);
  for (auto _ : state) stages::irls_iteration_level(solver, level);
  state.counters["pixels/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * stages::pyramid(solver)[static_cast<std::size_t>(level)].width() *
                                                      stages::pyramid(solver)[static_cast<std::size_t>(level)].height(),
                                                  benchmark::Counter::kIsRate);
}

void part_median(benchmark::State& state, int w, int h) {
  KINTRAJ_BENCH_FRAMES(state, w, h);
  auto solver = kf::make_solver(kf::preset::balanced);
  stages::prepare(solver, data->t, data->t1);
  stages::linearise_level(solver, 0);
  for (auto _ : state) stages::median_filter_level(solver, 0);
  state.counters["pixels/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * w * h, benchmark::Counter::kIsRate);
}

/// The forward-backward check and the depth-guided fill (flow/occlusion.hpp) on `balanced`
/// flows of the pair computed once: what `solve_with_occlusion_fill` adds to its two solves.
void part_occlusion_fill(benchmark::State& state, int w, int h) {
  KINTRAJ_BENCH_FRAMES(state, w, h);
  auto solver = kf::make_solver(kf::preset::balanced);
  const kintraj::scene_flow_field fwd = solver.solve(data->t, data->t1), bwd = solver.solve(data->t1, data->t);
  for (auto _ : state) {
    const auto m = kf::forward_backward_check(fwd, data->t, bwd, data->t1);
    const auto v = kf::fill_inconsistent(fwd, m, data->t.depth_m);
    benchmark::DoNotOptimize(v.vx.data());
  }
  const auto m = kf::forward_backward_check(fwd, data->t, bwd, data->t1);  // the counter, outside the timing
  double flagged = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) flagged += m(x, y) != 0;
  state.counters["flagged"] = flagged / (static_cast<double>(w) * h);
}

/// STREAM-style triad a = b + s c over float arrays of `bytes` in all (three arrays), on
/// the default OpenMP threads: the memory (or cache) bandwidth a streaming pass can reach.
void machine_triad(benchmark::State& state, std::size_t bytes) {
  const std::size_t n = bytes / (3 * sizeof(float));
  std::vector<float> a(n, 0.f), b(n, 1.f), c(n, 2.f);
  const long nn = static_cast<long>(n);
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (long i = 0; i < nn; ++i) a[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)] + 0.5f * c[static_cast<std::size_t>(i)];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.counters["bytes/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * 3.0 * sizeof(float) * static_cast<double>(n),
                                                 benchmark::Counter::kIsRate, benchmark::Counter::kIs1024);
}
}  // namespace

int main(int argc, char** argv) {
  const char* pool = kintraj_bench::choose_opencv_pool(argc, argv);
  if (!pool) return 1;
  benchmark::AddCustomContext("opencv_pool", pool);
  const std::pair<int, int> sizes[] = {{320, 240}, {640, 480}};
  for (const auto& [w, h] : sizes) {
    const std::string res = std::to_string(w) + "x" + std::to_string(h);
    for (const auto p : {kf::preset::fast, kf::preset::realtime, kf::preset::balanced, kf::preset::accurate})
      benchmark::RegisterBenchmark(("scene_flow/" + std::string(kf::to_string(p)) + "/" + res).c_str(), scene_flow, p, w, h, 0, 0, false)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    benchmark::RegisterBenchmark(("scene_flow/balanced_without_prior/" + res).c_str(), scene_flow, kf::preset::balanced, w, h, 0, 0, true)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    // Thread scaling: the same solves on exactly 1 and exactly 2 threads (OpenMP's threads
    // run everything, OpenCV's loops on one thread), and on 2 OpenMP threads with OpenCV's
    // loops on 2 (the defaults: on OpenMP's team with the one pool; with --opencv_pool=own
    // OpenCV's own workers, which then compete with the solver's threads for the cores).
    for (const auto p : {kf::preset::realtime, kf::preset::balanced}) {
      const std::string name = "threads/" + std::string(kf::to_string(p)) + "/" + res + "/threads:";
      for (const int threads : {1, 2})
        benchmark::RegisterBenchmark((name + std::to_string(threads)).c_str(), scene_flow, p, w, h, threads, 1, false)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      benchmark::RegisterBenchmark((name + "2/opencv:2").c_str(), scene_flow, p, w, h, 2, 2, false)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
    benchmark::RegisterBenchmark(("peer/dis_medium+depth/" + res).c_str(), peer_flow, peer::dis_medium, w, h)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("peer/dis_fast+depth/" + res).c_str(), peer_flow, peer::dis_fast, w, h)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("peer/farneback+depth/" + res).c_str(), peer_flow, peer::farneback, w, h)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("part/pyramid/" + res).c_str(), part_pyramid, w, h)->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("part/sift_matching/" + res).c_str(), part_sift, w, h)->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("part/median_filter/level0/" + res).c_str(), part_median, w, h)->Unit(benchmark::kMicrosecond)->UseRealTime();
    benchmark::RegisterBenchmark(("part/occlusion_check_and_fill/" + res).c_str(), part_occlusion_fill, w, h)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    for (int level = 0; level < 4; ++level) {
      const std::string l = "/level" + std::to_string(level) + "/" + res;
      benchmark::RegisterBenchmark(("part/linearise" + l).c_str(), part_linearise, level, w, h)
          ->Unit(benchmark::kMicrosecond)->UseRealTime();
      benchmark::RegisterBenchmark(("part/inner_iteration" + l).c_str(), part_inner_iteration, level, w, h)
          ->Unit(benchmark::kMicrosecond)->UseRealTime();
    }
  }
  // 3 MB fits the L2 caches (1 MB per core) only partly, 24 MB the shared L3, 768 MB neither.
  for (const std::size_t mb : {3, 24, 768})
    benchmark::RegisterBenchmark(("machine/triad/" + std::to_string(mb) + "MB").c_str(), machine_triad, mb << 20)
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
