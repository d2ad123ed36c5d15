// make_online_demo DIR: a small online-recognition demo for kintraj_online's test.
// Trains a model (DIR/model.yml) on the sliding windows of two synthetic gesture videos
// and writes a held-out person playing both gestures in a row as DIR/sequence (folder
// layout) with the played frames in DIR/played.csv (gesture,first_frame,last_frame).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <kintraj/kintraj.hpp>

using namespace kintraj;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_online_demo DIR\n");
    return 1;
  }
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
    pipeline::descriptor_settings d;
    std::vector<learn::video_features> samples;
    std::vector<int> labels;
    for (const auto& spec : synth::make_dataset(o)) {
      synth::video v(spec);
      const auto tracks = pipeline::track_video(v, p.tracking);
      for (auto& w : pipeline::training_windows(tracks, v.size(), p, d)) {
        samples.push_back(std::move(w));
        labels.push_back(spec.motion.kind == synth::gesture::ring ? 0 : 1);
      }
    }
    learn::classifier_params cp;
    cp.codebook.k = 16;
    cp.codebook.restarts = 1;
    cp.c_grid = {10};
    pipeline::online_model m;
    m.descriptors = d;
    m.classifier = learn::bow_classifier(cp);
    std::vector<const learn::video_features*> ptrs;
    for (const auto& s : samples) ptrs.push_back(&s);
    m.classifier.fit(ptrs, labels, {"ring", "push"});
    pipeline::save_online_model(dir / "model.yml", m);
    synth::playlist stream(synth::gesture_sequence(o, 1, o.gestures, 0, 0.5));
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
