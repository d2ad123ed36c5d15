// Rendering speed of the synthetic dataset: frames/s of one noisy RGB-D frame
// (ray casting, shading, Kinect v1 noise) and of the noise-free render alone.
#include <benchmark/benchmark.h>

#include <kintraj/kintraj.hpp>

namespace {

kintraj::synth::video make_video(int w, int h) {
  kintraj::synth::dataset_options o;
  o.subjects = 1;
  o.repetitions = 1;
  o.gestures = {kintraj::synth::gesture::ring};
  o.width = w;
  o.height = h;
  return kintraj::synth::video(kintraj::synth::make_dataset(o).front());
}

void frame(benchmark::State& st, int w, int h) {
  const kintraj::synth::video v = make_video(w, h);
  kintraj::synth::render_buffers clean;
  int i = 0;
  for (auto _ : st) {
    kintraj::rgbd_frame f = v.frame(i, clean);
    benchmark::DoNotOptimize(f.depth_m.data());
    i = (i + 7) % v.size();  // cycle through poses
  }
  const kintraj::rgbd_frame f = v.frame(0);
  if (f.width() != w || f.valid_depth_count() == 0) st.SkipWithError("bad frame");
  st.counters["frames/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

void clean_render(benchmark::State& st, int w, int h) {
  const kintraj::synth::video v = make_video(w, h);
  kintraj::synth::render_buffers clean;
  int i = 0;
  for (auto _ : st) {
    v.render_clean(i, clean);
    benchmark::DoNotOptimize(clean.depth.data());
    i = (i + 7) % v.size();
  }
  st.counters["frames/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

void flow(benchmark::State& st, int w, int h) {
  const kintraj::synth::video v = make_video(w, h);
  kintraj::synth::render_buffers clean;
  const kintraj::rgbd_frame f = v.frame(10, clean);
  for (auto _ : st) {
    kintraj::scene_flow_field sf = v.scene_flow(10, clean, f);
    benchmark::DoNotOptimize(sf.vx.data());
  }
  st.counters["frames/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK_CAPTURE(frame, 320x240, 320, 240)->Name("synth/render/320x240")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(frame, 640x480, 640, 480)->Name("synth/render/640x480")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(clean_render, 320x240, 320, 240)->Name("synth/render_clean/320x240")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(flow, 320x240, 320, 240)->Name("synth/ground_truth_flow/320x240")->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
