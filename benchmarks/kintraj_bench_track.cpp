// Cost of the dense tracker per frame on a synthetic scene flow, against a flow solve.
//
//   track/step/<W>x<H>:   one push (advance every live track, prune, re-seed) in steady state;
//   track/seed/<W>x<H>:   the sampling alone (structure tensor + grid) on an empty grid;
//   peer/dis_optical_flow/<W>x<H>: OpenCV's DIS optical flow (medium preset) on the same frames;
//   peer/estimate_scene_flow/<preset>/<W>x<H>: kintraj's scene-flow solve of the same pair, the
//                         cost the tracker should stay well under (10 %).
//   video_tracker/<W>x<H>/max_width:<N>: one push of the pipeline's tracker with its defaults
//                         (the `fast` flow solved, then tracked), the frames shrunk to N pixels
//                         wide (0: at their size): what a frame of a live stream costs (docs/capture.md).
//
// The scene: a textured disc turning about its own normal in front of a wall.  Its depth map
// is the same in every frame, so pushing the same frame and flow again and again is a
// consistent stream and the tracker reaches its steady state (tracks of every age).

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>
#include <opencv2/video/tracking.hpp>

#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/pipeline/video_tracker.hpp"
#include "kintraj/track/dense_tracker.hpp"

#include "opencv_pool.hpp"

namespace {
using namespace kintraj;

struct scene {
  rgbd_frame frame, next;
  scene_flow_field flow;
};

// Ray-cast the disc (radius 0.4 m at 1.5 m, tilted 0.5 rad, 0.03 rad per frame) and the wall at 2.5 m.
scene make_scene(int w, int h) {
  const double f = 525.0 * w / 640.0;
  pinhole_camera<double> cam{f, f, (w - 1) / 2.0, (h - 1) / 2.0, 1000.0};
  const Eigen::Vector3d c(0, 0, 1.5), e1(1, 0, 0), e2(0, std::cos(0.5), std::sin(0.5));
  const Eigen::Vector3d n = e1.cross(e2);
  const double omega = 0.03;
  auto texture = [](double a, double b) {
    return 0.5 + 0.18 * std::sin(41 * a + 3) * std::sin(37 * b) + 0.12 * std::sin(23 * a + 31 * b + 1) +
           0.1 * std::sin(71 * a - 53 * b);
  };
  scene s;
  for (int k = 0; k < 2; ++k) {
    rgbd_frame& fr = k == 0 ? s.frame : s.next;
    fr.camera = cam;
    fr.intensity = image<float>(w, h);
    fr.depth_m = image<float>(w, h);
  }
  s.flow = scene_flow_field(w, h);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(omega, n).toRotationMatrix();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d r((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
      const double sd = n.dot(c) / n.dot(r);
      const Eigen::Vector3d X = sd * r;
      const Eigen::Vector3d q = X - c;
      for (int k = 0; k < 2; ++k) {
        rgbd_frame& fr = k == 0 ? s.frame : s.next;
        const Eigen::Vector3d local = k == 0 ? q : Eigen::Vector3d(R.transpose() * q);
        if (q.norm() <= 0.4) {
          fr.intensity(u, v) = static_cast<float>(texture(local.dot(e1), local.dot(e2)));
          fr.depth_m(u, v) = static_cast<float>(X.z());
        } else {
          const Eigen::Vector3d W = 2.5 * r;
          fr.intensity(u, v) = static_cast<float>(texture(W.x() + 3, W.y()));
          fr.depth_m(u, v) = 2.5f;
        }
      }
      if (q.norm() <= 0.4) s.flow.set(u, v, (c + R * q - X).cast<float>());
      else s.flow.set(u, v, Eigen::Vector3f::Zero());
    }
  return s;
}

void track_step(benchmark::State& state, int w, int h) {
  const scene s = make_scene(w, h);
  track::dense_tracker<> tracker;
  tracker.push(s.frame);
  std::size_t emitted = 0;
  auto sink = [&](trajectory&&) { ++emitted; };
  for (int i = 0; i < 40; ++i) tracker.push(s.frame, s.flow, nullptr, sink);  // steady state
  for (auto _ : state) {
    tracker.push(s.frame, s.flow, nullptr, sink);
    benchmark::DoNotOptimize(emitted);
  }
  state.counters["frames/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["live"] = static_cast<double>(tracker.live().size());
  state.counters["out/frame"] = static_cast<double>(emitted) / static_cast<double>(40 + state.iterations());
  if (tracker.live().empty() || emitted == 0) state.SkipWithError("the tracker produced no tracks");
}

void track_seed(benchmark::State& state, int w, int h) {
  const scene s = make_scene(w, h);
  const track::grid_sampling sampling;
  const track::cell_grid grid(s.frame.width(), s.frame.height(), sampling.stride());
  std::size_t n = 0;
  for (auto _ : state) {
    const auto seeds = sampling.seed(s.frame, grid);
    n = seeds.size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["frames/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["seeds"] = static_cast<double>(n);
}

void video_tracker_push(benchmark::State& state, int w, int h, int max_width) {
  const scene s = make_scene(w, h);
  pipeline::video_tracking_params p;
  p.max_width = max_width;
  pipeline::video_tracker<> tracker(p);
  std::size_t emitted = 0;
  auto sink = [&](trajectory&&) { ++emitted; };
  // The disc turns forth and back: a consistent stream, tracks of every age after 20 pushes.
  int k = 0;
  for (; k < 20; ++k) tracker.push(k % 2 ? s.next : s.frame, sink);
  for (auto _ : state) {
    tracker.push(k++ % 2 ? s.next : s.frame, sink);
    benchmark::DoNotOptimize(emitted);
  }
  state.counters["frames/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["live"] = static_cast<double>(tracker.live().size());
  state.counters["width"] = static_cast<double>(tracker.working_size().width);
  if (tracker.live().empty()) state.SkipWithError("the tracker has no live tracks");
}

void peer_scene_flow(benchmark::State& state, int w, int h, flow::preset p) {
  const scene s = make_scene(w, h);
  scene_flow_field out;
  for (auto _ : state) {
    out = flow::estimate_scene_flow(s.frame, s.next, p);
    benchmark::DoNotOptimize(out.vx.data());
  }
  state.counters["frames/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

void peer_dis(benchmark::State& state, int w, int h) {
  const scene s = make_scene(w, h);
  cv::Mat a, b;
  as_mat(s.frame.intensity).convertTo(a, CV_8U, 255);
  as_mat(s.next.intensity).convertTo(b, CV_8U, 255);
  auto dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
  cv::Mat flow;
  for (auto _ : state) {
    dis->calc(a, b, flow);
    benchmark::DoNotOptimize(flow.data);
  }
  state.counters["frames/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}
}  // namespace

int main(int argc, char** argv) {
  const char* pool = kintraj_bench::choose_opencv_pool(argc, argv);
  if (!pool) return 1;
  benchmark::AddCustomContext("opencv_pool", pool);
  for (const auto& [w, h] : {std::pair{320, 240}, std::pair{640, 480}}) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    const auto bind = [w = w, h = h](void (*fn)(benchmark::State&, int, int)) {
      return [fn, w, h](benchmark::State& st) { fn(st, w, h); };
    };
    benchmark::RegisterBenchmark(("track/step/" + size).c_str(), bind(track_step))->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("track/seed/" + size).c_str(), bind(track_seed))->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("peer/dis_optical_flow/" + size).c_str(), bind(peer_dis))->Unit(benchmark::kMillisecond);
    for (const auto p : {flow::preset::fast, flow::preset::balanced})
      benchmark::RegisterBenchmark(("peer/estimate_scene_flow/" + std::string(flow::to_string(p)) + "/" + size).c_str(),
                                   [w = w, h = h, p](benchmark::State& st) { peer_scene_flow(st, w, h, p); })
          ->Unit(benchmark::kMillisecond);
    for (const int mw : {0, 320})
      if (mw == 0 || w > mw)
        benchmark::RegisterBenchmark(("video_tracker/" + size + "/max_width:" + std::to_string(mw)).c_str(),
                                     [w = w, h = h, mw](benchmark::State& st) { video_tracker_push(st, w, h, mw); })
            ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
