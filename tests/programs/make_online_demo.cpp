// make_online_demo DIR [WxH]: a small online-recognition demo for kintraj_online's test.
// Trains a model (DIR/model.yml) on the sliding windows of two synthetic gesture videos
// and writes a held-out person playing both gestures in a row as DIR/sequence (folder
// layout) with the played frames in DIR/played.csv (gesture,first_frame,last_frame).
// With a size (e.g. 640x480; 4:3): the measurement of docs/capture.md instead, at the library's
// tracker and online defaults: the five gestures by two people (difficulty 0.5), the model
// with its tracking section, and a third person playing the five gestures four times (about
// 65 s at 30 fps) for `kintraj_online --live`.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <kintraj/kintraj.hpp>

using namespace kintraj;

int main(int argc, char** argv) {
  int width = 0, height = 0;
  if (argc == 3 && std::sscanf(argv[2], "%dx%d", &width, &height) != 2) width = 0;
  if ((argc != 2 && argc != 3) || (argc == 3 && (width < 32 || height * 4 != width * 3))) {
    std::fprintf(stderr, "usage: make_online_demo DIR [WxH, 4:3, at least 32x24]\n");
    return 1;
  }
  const bool measurement = width > 0;
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    synth::dataset_options o;
    o.subjects = 1;
    o.repetitions = 1;
    o.gestures = {synth::gesture::ring, synth::gesture::push};
    o.width = 160;
    o.height = 120;
    o.seed = 5;
    o.difficulty = 0.3;
    pipeline::online_params p;  // kintraj_online's test passes the same --stride, --min-parts, --spread
    p.tracking.sampling.stride_px = 3;
    p.min_parts = 4;
    p.min_spread_m = 0.015;
    if (measurement) {
      o.subjects = 2;
      o.gestures = {synth::gesture::ring, synth::gesture::push, synth::gesture::rotation, synth::gesture::flexion,
                    synth::gesture::triangle};
      o.width = width;
      o.height = height;
      o.difficulty = 0.5;
      p = {};
    }
    pipeline::descriptor_settings d;
    std::vector<learn::video_features> samples;
    std::vector<int> labels;
    for (const auto& spec : synth::make_dataset(o)) {
      synth::video v(spec);
      const auto tracks = pipeline::track_video(v, p.tracking);
      for (auto& w : pipeline::training_windows(tracks, v.size(), p, d)) {
        samples.push_back(std::move(w));
        labels.push_back(static_cast<int>(std::find(o.gestures.begin(), o.gestures.end(), spec.motion.kind) - o.gestures.begin()));
      }
    }
    learn::classifier_params cp;
    cp.codebook.k = measurement ? 40 : 16;
    cp.codebook.restarts = 1;
    cp.c_grid = {10};
    pipeline::online_model m;
    m.descriptors = d;
    m.classifier = learn::bow_classifier(cp);
    std::vector<const learn::video_features*> ptrs;
    for (const auto& s : samples) ptrs.push_back(&s);
    std::vector<std::string> names;
    for (const auto g : o.gestures) names.emplace_back(synth::to_string(g));
    m.classifier.fit(ptrs, labels, names);
    if (measurement) m.tracking = p.tracking;
    pipeline::save_online_model(dir / "model.yml", m);
    auto played_gestures = o.gestures;
    if (measurement)
      for (int k = 0; k < 3; ++k) played_gestures.insert(played_gestures.end(), o.gestures.begin(), o.gestures.end());
    synth::playlist stream(synth::gesture_sequence(o, measurement ? 2 : 1, played_gestures, 0, 0.5));
    const std::size_t n = io::write_sequence(dir / "sequence", stream, o.fps);
    std::ofstream played(dir / "played.csv");
    played << "gesture,first_frame,last_frame\n";
    for (const auto& g : stream.played()) played << synth::to_string(g.kind) << ',' << g.first_frame << ',' << g.last_frame << '\n';
    std::printf("%zu training windows, %zu frames in %s\n", samples.size(), n, (dir / "sequence").c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_online_demo: %s\n", e.what());
    return 1;
  }
}
