#include <kintraj/pipeline/online_recognizer.hpp>

#include <kintraj/io/vector_frame_source.hpp>
#include <kintraj/pipeline/decision_segments.hpp>
#include <kintraj/synth/playlist.hpp>
#include <kintraj/testing/synthetic_gestures.hpp>
#include <kintraj/pipeline/track_video.hpp>

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace kintraj;

namespace {

trajectory line_track(int id, int start, int n, Eigen::Vector3d step) {
  trajectory t;
  t.id = id;
  t.start_frame = start;
  for (int i = 0; i < n; ++i) {
    t.points.push_back(Eigen::Vector3d(0, 0, 2) + i * step);
    t.pixels.emplace_back(static_cast<float>(i), 0.f);
  }
  return t;
}

/// A one-channel model trained in milliseconds on testing::synthetic_gesture_video.
pipeline::online_model tiny_model() {
  learn::classifier_params cp;
  cp.codebook.k = 8;
  cp.c_grid = {10};
  std::vector<learn::video_features> v;
  std::vector<int> y;
  const auto f = kinematics::make_paper_descriptor();
  for (int g = 0; g < 4; ++g)
    for (int r = 0; r < 3; ++r) {
      v.push_back({{kinematics::descriptor_matrix(f, testing::synthetic_gesture_video(g, 100u * g + r + 1))}});
      y.push_back(g);
    }
  std::vector<const learn::video_features*> p;
  for (const auto& x : v) p.push_back(&x);
  pipeline::online_model m;
  m.classifier = learn::bow_classifier(cp);
  m.classifier.fit(p, y, testing::synthetic_gesture_names());
  return m;
}

}  // namespace

TEST_CASE("window_parts clips tracks to the window and drops short or still parts", "[pipeline]") {
  const std::vector<trajectory> tracks{
      line_track(0, 0, 30, {0.01, 0, 0}),    // frames 0..29: straddles the start of [20, 49]
      line_track(1, 25, 10, {0.01, 0, 0}),   // 25..34: inside
      line_track(2, 45, 15, {0.01, 0, 0}),   // 45..59: only 5 points inside
      line_track(3, 20, 30, {0, 0, 0}),      // still
      line_track(4, 60, 10, {0.01, 0, 0})};  // after the window
  const auto parts = pipeline::window_parts(tracks, 20, 49, 6, 0.005);
  REQUIRE(parts.size() == 2);
  CHECK(parts[0].id == 0);
  CHECK(parts[0].start_frame == 20);
  CHECK(parts[0].size() == 10);
  CHECK(parts[0].points.front().isApprox(tracks[0].points[20]));
  CHECK(parts[0].points.back().isApprox(tracks[0].points[29]));
  CHECK(parts[0].pixels.size() == 10);
  CHECK(parts[1].id == 1);
  CHECK(parts[1].size() == 10);
  // A lower point threshold admits the 5-point tail of track 2; no spread threshold admits the still track.
  CHECK(pipeline::window_parts(tracks, 20, 49, 5, 0.005).size() == 3);
  CHECK(pipeline::window_parts(tracks, 20, 49, 5, 0.0).size() == 4);
}

TEST_CASE("model files keep the descriptor settings and refuse multi-channel models", "[pipeline]") {
  pipeline::online_model m = tiny_model();
  m.descriptors.kin.fps = 25;
  m.descriptors.window = 15;
  m.descriptors.stride = 3;
  const auto path = std::filesystem::temp_directory_path() / "kintraj_online_model_test.yml";
  pipeline::save_online_model(path, m);
  const pipeline::online_model back = pipeline::load_online_model(path);
  CHECK(back.classifier.fingerprint() == m.classifier.fingerprint());
  CHECK(back.descriptors.kin.fps == 25);
  CHECK(back.descriptors.window == 15);
  CHECK(back.descriptors.stride == 3);
  m.descriptors.channels = "0-3/4-7";
  pipeline::save_online_model(path, m);
  CHECK_THROWS_WITH(pipeline::load_online_model(path), Catch::Contains("one-channel"));
  std::filesystem::remove(path);
  CHECK_THROWS_AS(pipeline::load_online_model(path), file_error);
}

TEST_CASE("model files keep the tracking section, and a model without one reads as none", "[pipeline]") {
  pipeline::online_model m = tiny_model();
  const auto path = std::filesystem::temp_directory_path() / "kintraj_online_model_tracking_test.yml";
  pipeline::save_online_model(path, m);
  CHECK_FALSE(pipeline::load_online_model(path).tracking);
  pipeline::video_tracking_params t;
  t.flow_preset = flow::preset::realtime;
  t.sampling.stride_px = 7;
  t.pruning.length = 11;
  t.pruning.min_spread_m = 0.015;
  t.noise_aware.reset();
  t.static_camera = flow::motion_region_params{};
  m.tracking = t;
  pipeline::save_online_model(path, m);
  const auto back = pipeline::load_online_model(path).tracking;
  REQUIRE(back);
  CHECK(back->key() == t.key());
  CHECK(back->key() != pipeline::video_tracking_params{}.key());
  std::filesystem::remove(path);
}

TEST_CASE("model files keep the dense features and depth smoothing, and refuse body-frame features", "[pipeline]") {
  pipeline::online_model m = tiny_model();
  m.descriptors.features = "kin,tshape";
  m.descriptors.depth_sigma_frames = 3;
  const auto path = std::filesystem::temp_directory_path() / "kintraj_online_model_dense_test.yml";
  pipeline::save_online_model(path, m);
  const pipeline::online_model back = pipeline::load_online_model(path);
  CHECK(back.descriptors.features == "kin,tshape");
  CHECK(back.descriptors.depth_sigma_frames == 3);
  m.descriptors.features = "bkin,pos";
  pipeline::save_online_model(path, m);
  CHECK_THROWS_WITH(pipeline::load_online_model(path), Catch::Contains("skeleton joints"));
  m.descriptors.features = "kin,hof";
  pipeline::save_online_model(path, m);
  CHECK_THROWS_WITH(pipeline::load_online_model(path), Catch::Contains("unknown feature 'hof'"));
  std::filesystem::remove(path);
}

TEST_CASE("model files trained with per-video normalisation or a temporal pyramid are refused, naming the file", "[pipeline]") {
  // kintraj_gesture train writes these keys; online recognition cannot compute such descriptors,
  // so a model with them must not load as if they were off.
  const pipeline::online_model m = tiny_model();
  const auto path = std::filesystem::temp_directory_path() / "kintraj_online_model_norm_test.yml";
  const auto save_with = [&](int normalise, int pyramid) {
    m.classifier.save(path, [&](cv::FileStorage& fs) {
      const auto& d = m.descriptors;
      fs << "descriptor" << "{" << "fps" << d.kin.fps << "sigma_frames" << d.kin.smoothing_sigma_frames << "step_m"
         << d.kin.step_m << "min_speed_mps" << d.kin.min_speed_mps << "min_height_m" << d.kin.min_height_m
         << "compress_tails" << int(d.kin.compress_tails) << "window" << d.window << "stride" << d.stride << "channels"
         << d.channels << "features" << d.features << "pyramid" << pyramid << "normalise" << normalise << "}";
    });
  };
  save_with(0, 1);
  CHECK_NOTHROW(pipeline::load_online_model(path));
  save_with(1, 1);
  CHECK_THROWS_WITH(pipeline::load_online_model(path), Catch::Contains("--normalise on") && Catch::Contains(path.string()));
  save_with(0, 2);
  CHECK_THROWS_WITH(pipeline::load_online_model(path), Catch::Contains("--pyramid 2") && Catch::Contains(path.string()));
  std::filesystem::remove(path);
}

TEST_CASE("describe_parts puts the features side by side on the same windows, after depth smoothing", "[pipeline]") {
  // Tracks of 5 points (too short for tshape, which needs 6) and of 20: only the long ones give rows.
  std::vector<trajectory> parts{line_track(0, 0, 5, {0.01, 0, 0}), line_track(1, 0, 20, {0.01, 0.002, 0.005}),
                                line_track(2, 3, 20, {0, -0.01, 0})};
  pipeline::descriptor_settings d;
  d.features = "kin,tshape";
  const auto v = pipeline::describe_parts(parts, d);
  REQUIRE(v.channels.size() == 1);
  REQUIRE(v.channels[0].rows() == 2);
  REQUIRE(v.channels[0].cols() == 8 + 15);
  const Eigen::MatrixXd kin = kinematics::descriptor_matrix(kinematics::make_paper_descriptor(d.kin), {parts[1], parts[2]});
  const Eigen::MatrixXd shape = kinematics::descriptor_matrix(kinematics::displacement_shape<5>{}, {parts[1], parts[2]});
  CHECK(v.channels[0].leftCols(8).isApprox(kin));
  CHECK(v.channels[0].rightCols(15).isApprox(shape));
  d.features = "kin";
  CHECK(pipeline::describe_parts(parts, d).channels[0].rows() == 3);  // kin alone keeps the 5-point track
  // Depth smoothing: a track whose depth alternates +-1 cm about a straight lateral line gives,
  // smoothed, a shape nearer the noiseless line's.
  trajectory noisy = line_track(3, 0, 20, {0.01, 0, 0});
  for (std::size_t i = 0; i < noisy.points.size(); ++i) noisy.points[i].z() += i % 2 ? 0.01 : -0.01;
  const Eigen::VectorXd clean = kinematics::displacement_shape<5>{}(line_track(3, 0, 20, {0.01, 0, 0}));
  d.features = "tshape";
  const Eigen::VectorXd raw = pipeline::describe_parts({noisy}, d).channels[0].row(0).transpose();
  d.depth_sigma_frames = 3;
  const Eigen::VectorXd smooth = pipeline::describe_parts({noisy}, d).channels[0].row(0).transpose();
  CHECK((smooth - clean).norm() < 0.5 * (raw - clean).norm());
}

TEST_CASE("a still scene gives no gesture decisions, one every N frames", "[pipeline]") {
  synth::sequence_spec s;
  s.width = 64;
  s.height = 48;
  s.motion.kind = synth::gesture::push;
  const synth::video v(s);
  std::vector<rgbd_frame> frames(25, v.frame(0));
  for (std::size_t i = 0; i < frames.size(); ++i) frames[i].timestamp_s = static_cast<double>(i) / 30;
  io::vector_frame_source src(std::move(frames));
  pipeline::online_params p;
  p.every_frames = 5;
  pipeline::online_recognizer<> r(tiny_model(), p);
  std::vector<pipeline::online_decision> ds;
  CHECK(pipeline::recognise(src, r, [&](const pipeline::online_decision& d) { ds.push_back(d); }) == 25);
  REQUIRE(ds.size() == 5);
  for (std::size_t i = 0; i < ds.size(); ++i) {
    CHECK(ds[i].frame == static_cast<int>(5 * i + 4));
    CHECK(ds[i].label == -1);
    CHECK(ds[i].kind == pipeline::decision_kind::too_little_motion);
    CHECK(ds[i].parts == 0);
  }
  CHECK(r.push(v.frame(0)) == std::nullopt);
  CHECK_THROWS_AS(r.push(synth::video([] {
                           synth::sequence_spec t;
                           t.width = 32;
                           t.height = 24;
                           return t;
                         }()).frame(0)),
                  invalid_argument);
}

// The end-to-end test: train on the sliding windows of single-gesture synthetic videos of two
// people, then recognise a third person playing the five gestures in a row.  160x120, sampling
// stride 3, difficulty 0.3; about 2 minutes on a loaded 2-core machine (label slow).
TEST_CASE("online recognition finds the gestures played one after another", "[learn][slow]") {
  synth::dataset_options o;
  o.subjects = 2;
  o.repetitions = 1;
  o.width = 160;
  o.height = 120;
  o.seed = 5;
  o.difficulty = 0.3;
  pipeline::online_params p;
  p.tracking.sampling.stride_px = 3;
  // The absolute 1 cm static test this scenario's accuracy was measured with (docs/capture.md).
  // With the library's default noise-aware test, 3 of the 5 played gestures get the right
  // majority label here (measured when the default became the one of every program).
  p.tracking.noise_aware.reset();
  p.tracking.pruning.min_spread_m = 0.01;
  p.min_parts = 4;
  p.min_spread_m = 0.015;
  pipeline::descriptor_settings d;
  d.kin.fps = o.fps;
  std::vector<learn::video_features> samples;
  std::vector<int> labels;
  std::vector<std::string> names;
  for (const auto g : o.gestures) names.emplace_back(synth::to_string(g));
  for (const auto& spec : synth::make_dataset(o)) {
    synth::video v(spec);
    const auto tracks = pipeline::track_video(v, p.tracking);
    const int label = static_cast<int>(spec.motion.kind);
    for (auto& w : pipeline::training_windows(tracks, v.size(), p, d)) {
      samples.push_back(std::move(w));
      labels.push_back(label);
    }
  }
  REQUIRE(samples.size() >= 20);
  learn::classifier_params cp;
  cp.codebook.k = 40;
  cp.codebook.restarts = 1;
  pipeline::online_model m;
  m.descriptors = d;
  m.classifier = learn::bow_classifier(cp);
  std::vector<const learn::video_features*> ptrs;
  for (const auto& s : samples) ptrs.push_back(&s);
  m.classifier.fit(ptrs, labels, names);

  synth::playlist stream(synth::gesture_sequence(o, /*subject=*/2, o.gestures, /*rep=*/0, /*idle_s=*/1.0));
  pipeline::online_recognizer<> r(m, p);
  std::vector<pipeline::online_decision> ds;
  pipeline::recognise(stream, r, [&](const pipeline::online_decision& x) { ds.push_back(x); });
  REQUIRE(static_cast<int>(ds.size()) == stream.size() / p.every_frames);

  std::vector<pipeline::labelled_segment> played;
  for (const auto& g : stream.played()) played.push_back({static_cast<int>(g.kind), g.first_frame, g.last_frame});
  const auto matches = pipeline::match_segments(played, pipeline::decision_segments(pipeline::smooth_decisions(ds, 2), p.every_frames));
  const int tolerance = static_cast<int>(std::lround(1.0 * o.fps));  // 1 s
  int correct = 0, within = 0;
  for (const auto& x : matches) {
    correct += x.correct();
    within += x.correct() && x.within(tolerance);
    UNSCOPED_INFO("played " << names[static_cast<std::size_t>(x.played.label)] << " [" << x.played.first_frame << ", "
                            << x.played.last_frame << "]: majority "
                            << (x.majority >= 0 ? names[static_cast<std::size_t>(x.majority)] : "none") << ", boundary errors "
                            << x.start_error << " / " << x.end_error << " frames");
  }
  if (std::getenv("KINTRAJ_VERBOSE")) {
    for (const auto& x : ds)
      std::printf("frame %4d  %-9s %8.3f  parts %zu\n", x.frame, x.name(names).c_str(), x.score, x.parts);
    std::printf("segments correct %d / %zu, boundaries within 1 s %d\n", correct, matches.size(), within);
  }
  // Majority label right for >= 80 % of the played gestures, and the boundaries of those
  // within 1 s.
  CHECK(5 * correct >= 4 * static_cast<int>(matches.size()));
  CHECK(within == correct);
}
