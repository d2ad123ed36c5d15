#include <kintraj/pipeline/model_file.hpp>

#include <kintraj/pipeline/online_recognizer.hpp>
#include <kintraj/pipeline/video_descriptors.hpp>
#include <kintraj/testing/synthetic_gestures.hpp>

#include "pipeline/skeletons.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

using namespace kintraj;

namespace {

/// The skeleton of gesture `g` (0 circle, 1 swipe) at a speed and size set by `seed`.
std::vector<trajectory> model_skeleton_video(int g, int seed, int n = 61) {
  return testing_support::skeleton_video(n, g == 0 ? testing_support::skeleton_gesture::circle
                                                   : testing_support::skeleton_gesture::swipe,
                                         0.15 + 0.02 * (seed % 5), 0.08 + 0.01 * (seed % 3), seed);
}

/// A classifier fitted on `videos` (labels `y`, two classes), k = 6, one C.
learn::bow_classifier model_fitted(const std::vector<learn::video_features>& videos, const std::vector<int>& y) {
  learn::classifier_params cp;
  cp.codebook.k = 6;
  cp.c_grid = {1};
  std::vector<const learn::video_features*> p;
  for (const auto& v : videos) p.push_back(&v);
  learn::bow_classifier c(cp);
  c.fit(p, y, {"circle", "swipe"});
  return c;
}

bool same_features(const learn::video_features& a, const learn::video_features& b) {
  if (a.channels.size() != b.channels.size()) return false;
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    const auto& x = a.channels[c];
    const auto& y = b.channels[c];
    if (x.rows() != y.rows() || x.cols() != y.cols() || !(x.array() == y.array()).all()) return false;
  }
  return true;
}

/// Writes a model file holding `c` and the sections `extra` writes (to forge old or broken files).
void write_raw_model(const std::filesystem::path& path, const learn::bow_classifier& c, const std::function<void(cv::FileStorage&)>& extra) {
  c.save(path, extra);
}

/// A fitted classifier on the paper's descriptor of the synthetic videos (one channel).
learn::bow_classifier model_test_classifier() {
  std::vector<learn::video_features> v;
  std::vector<int> y;
  for (int g = 0; g < 2; ++g)
    for (int r = 0; r < 3; ++r) {
      v.push_back({{kinematics::descriptor_matrix(kinematics::make_paper_descriptor(), testing::synthetic_gesture_video(g, 10u * g + r + 1))}});
      y.push_back(g);
    }
  return model_fitted(v, y);
}

}  // namespace

TEST_CASE("a gesture model file round-trips the classifier, every descriptor setting and the tracking section", "[pipeline]") {
  pipeline::gesture_model m;
  m.classifier = model_test_classifier();
  pipeline::feature_spec& d = m.descriptors;
  d.kin.fps = 25;
  d.kin.smoothing_sigma_frames = 1.25;
  d.kin.step_m = 0.0125;
  d.kin.min_speed_mps = 0.07;
  d.kin.min_height_m = 3e-4;
  d.kin.compress_tails = false;
  d.window = 12;
  d.stride = 4;
  d.pyramid = 2;
  d.channels = "0-3/4-7";
  d.features = "kin,tshape";
  d.normalise = true;
  d.depth_sigma_frames = 2.5;
  pipeline::video_tracking_params t;
  t.flow_preset = flow::preset::fast;
  t.sampling.stride_px = 7;
  t.pruning.length = 11;
  t.pruning.min_spread_m = 0.03;
  t.static_camera = flow::motion_region_params{};
  m.tracking = t;
  const auto path = std::filesystem::temp_directory_path() / "kintraj_model_file_roundtrip.yml";
  pipeline::save_gesture_model(path, m);
  const pipeline::gesture_model back = pipeline::load_gesture_model(path);
  cv::FileStorage fs(path.string(), cv::FileStorage::READ);
  CHECK(static_cast<int>(fs["model_format"]) == pipeline::model_format_version);
  fs.release();
  std::filesystem::remove(path);

  CHECK(back.classifier.fingerprint() == m.classifier.fingerprint());
  CHECK(back.classifier.class_names() == m.classifier.class_names());
  const pipeline::feature_spec& e = back.descriptors;
  CHECK(e.kin.fps == d.kin.fps);
  CHECK(e.kin.smoothing_sigma_frames == d.kin.smoothing_sigma_frames);
  CHECK(e.kin.step_m == d.kin.step_m);
  CHECK(e.kin.min_speed_mps == d.kin.min_speed_mps);
  CHECK(e.kin.min_height_m == d.kin.min_height_m);
  CHECK(e.kin.compress_tails == d.kin.compress_tails);
  CHECK(e.window == d.window);
  CHECK(e.stride == d.stride);
  CHECK(e.pyramid == d.pyramid);
  CHECK(e.channels == d.channels);
  CHECK(e.features == d.features);
  CHECK(e.normalise == d.normalise);
  CHECK(e.depth_sigma_frames == d.depth_sigma_frames);
  CHECK(e.key() == d.key());
  REQUIRE(back.tracking);
  CHECK(back.tracking->key() == t.key());

  // Without a tracking section the model reads none.
  m.tracking.reset();
  pipeline::save_gesture_model(path, m);
  CHECK_FALSE(pipeline::load_gesture_model(path).tracking);
  std::filesystem::remove(path);
}

TEST_CASE("a library user rebuilds the descriptors of a saved skeleton model from the headers alone", "[pipeline]") {
  // Training as `kintraj_gesture train --feature-preset skeleton` does it: the preset's
  // descriptors of each video, a classifier, one model file.
  const auto preset = pipeline::video_descriptor_params::preset("skeleton");
  std::vector<learn::video_features> train;
  std::vector<int> y;
  for (int g = 0; g < 2; ++g)
    for (int r = 0; r < 3; ++r) {
      train.push_back(pipeline::describe_tracks(model_skeleton_video(g, 3 * g + r), preset));
      y.push_back(g);
    }
  REQUIRE(train.front().channels.size() == 4);  // the preset's four joint groups
  const learn::bow_classifier trained = model_fitted(train, y);
  const auto path = std::filesystem::temp_directory_path() / "kintraj_model_file_skeleton.yml";
  pipeline::save_gesture_model(path, trained, preset);

  // The user: the file alone gives the descriptors and the classifier.
  const pipeline::gesture_model m = pipeline::load_gesture_model(path);
  std::filesystem::remove(path);
  CHECK(m.descriptors.key() == preset.key());
  CHECK(m.descriptors.features == "bkin,pos,disp,shape");
  CHECK(m.descriptors.channels == "0-3/4-7/8-11/12-19");
  CHECK(m.descriptors.window == 30);
  for (int g = 0; g < 2; ++g) {
    const auto tracks = model_skeleton_video(g, 40 + g);
    const learn::video_features mine = pipeline::describe_tracks(tracks, m.descriptors);
    const learn::video_features theirs = pipeline::describe_tracks(tracks, preset);
    REQUIRE(mine.channels.size() == 4);
    CHECK(mine.channels[1].rows() > 0);
    CHECK(same_features(mine, theirs));
    const auto a = m.classifier.predict(mine), b = trained.predict(theirs);
    CHECK(a.label == b.label);
    CHECK((a.scores.array() == b.scores.array()).all());
  }
}

TEST_CASE("model files without model_format (version 1) load with the defaults of the keys older writers left out", "[pipeline]") {
  const learn::bow_classifier c = model_test_classifier();
  const auto path = std::filesystem::temp_directory_path() / "kintraj_model_file_v1.yml";
  SECTION("as kintraj_gesture train wrote them: every key, and a tracking section") {
    write_raw_model(path, c, [](cv::FileStorage& fs) {
      fs << "descriptor" << "{" << "fps" << 30.0 << "sigma_frames" << 0.0 << "step_m" << 0.01 << "min_speed_mps" << 0.05
         << "min_height_m" << 2e-4 << "compress_tails" << 1 << "window" << 30 << "stride" << 5 << "channels"
         << "0-3/4-7/8-11/12-19" << "features" << "bkin,pos,disp,shape" << "pyramid" << 1 << "normalise" << 0
         << "depth_sigma_frames" << 0.0 << "}";
      fs << "tracking" << "{" << "flow_preset" << "balanced" << "static_camera" << 0 << "stride_px" << 5 << "length" << 15
         << "min_spread_m" << 0.015 << "noise_aware" << 1 << "region_noise" << 0 << "}";
    });
    const auto m = pipeline::load_gesture_model(path);
    auto expect = pipeline::video_descriptor_params::preset("skeleton");
    expect.kin.smoothing_sigma_frames = 0;
    CHECK(m.descriptors.key() == expect.key());
    REQUIRE(m.tracking);
    CHECK(m.tracking->sampling.stride_px == 5);
    CHECK(m.tracking->noise_aware);
  }
  SECTION("as the first writers did: no features, pyramid, normalise, depth smoothing nor channels") {
    write_raw_model(path, c, [](cv::FileStorage& fs) {
      fs << "descriptor" << "{" << "fps" << 25.0 << "sigma_frames" << 1.5 << "step_m" << 0.01 << "min_speed_mps" << 0.05
         << "min_height_m" << 2e-4 << "compress_tails" << 1 << "window" << 0 << "stride" << 5 << "}";
    });
    const auto m = pipeline::load_gesture_model(path);
    CHECK(m.descriptors.features == "kin");
    CHECK(m.descriptors.pyramid == 1);
    CHECK_FALSE(m.descriptors.normalise);
    CHECK(m.descriptors.depth_sigma_frames == 0);
    CHECK(m.descriptors.channels == "all");
    CHECK(m.descriptors.kin.fps == 25);
    CHECK_FALSE(m.tracking);
    // The online recogniser reads the same file through the same reader.
    CHECK(pipeline::load_online_model(path).descriptors.kin.fps == 25);
  }
  std::filesystem::remove(path);
}

TEST_CASE("a newer, malformed or incomplete model file is refused naming the file and the problem", "[pipeline]") {
  const learn::bow_classifier c = model_test_classifier();
  const auto path = std::filesystem::temp_directory_path() / "kintraj_model_file_bad.yml";
  const pipeline::feature_spec good;
  const auto refused = [&](const std::function<void(cv::FileStorage&)>& extra, const std::string& what) {
    write_raw_model(path, c, extra);
    CHECK_THROWS_AS(pipeline::load_gesture_model(path), file_error);
    CHECK_THROWS_WITH(pipeline::load_gesture_model(path), Catch::Contains(path.string()) && Catch::Contains(what));
  };
  refused([](cv::FileStorage& fs) { fs << "model_format" << pipeline::model_format_version + 1; },
          "is newer than this build reads");
  refused([](cv::FileStorage&) {}, "no 'descriptor' section");
  refused([](cv::FileStorage& fs) { fs << "model_format" << "two"; }, "bad 'model_format'");
  // Version 2 writes every key: one missing is a broken file, not an old one.
  refused([](cv::FileStorage& fs) {
    fs << "model_format" << 2 << "descriptor" << "{" << "fps" << 30.0 << "sigma_frames" << 1.5 << "step_m" << 0.01
       << "min_speed_mps" << 0.05 << "min_height_m" << 2e-4 << "compress_tails" << 1 << "window" << 0 << "stride" << 5 << "}";
  }, "has no 'channels'");
  refused([](cv::FileStorage& fs) {
    fs << "descriptor" << "{" << "fps" << 30.0 << "sigma_frames" << 1.5 << "step_m" << 0.01 << "min_height_m" << 2e-4
       << "compress_tails" << 1 << "window" << 0 << "stride" << 5 << "}";
  }, "has no 'min_speed_mps'");
  auto bad = good;
  bad.features = "kin,hof";
  refused([&](cv::FileStorage& fs) { pipeline::write_descriptor_section(fs, bad); }, "unknown feature 'hof'");
  bad = good;
  bad.pyramid = 9;
  refused([&](cv::FileStorage& fs) { pipeline::write_descriptor_section(fs, bad); }, "pyramid must be 1 to 4");
  bad = good;
  bad.kin.fps = 0;
  refused([&](cv::FileStorage& fs) { pipeline::write_descriptor_section(fs, bad); }, "fps and step_m must be > 0");
  bad = good;
  bad.channels = "0-3/x";
  refused([&](cv::FileStorage& fs) { pipeline::write_descriptor_section(fs, bad); }, "channels");
  std::filesystem::remove(path);
}
