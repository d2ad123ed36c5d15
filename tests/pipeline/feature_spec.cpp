#include <kintraj/pipeline/feature_spec.hpp>

#include <kintraj/learn/evaluate.hpp>
#include <kintraj/learn/protocol.hpp>
#include <kintraj/pipeline/online_recognizer.hpp>
#include <kintraj/testing/synthetic_gestures.hpp>

#include "pipeline/skeletons.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

using namespace kintraj;

namespace {

/// A track of `n` points from frame `start` on a helix-like path (so every feature is non-trivial).
trajectory curved_track(std::int64_t id, int start, int n, double phase) {
  trajectory t;
  t.id = id;
  t.start_frame = start;
  for (int i = 0; i < n; ++i) {
    const double a = 0.15 * i + phase;
    t.points.emplace_back(0.1 * std::cos(a) + 0.002 * i, 0.08 * std::sin(1.3 * a), 2.0 + 0.01 * std::sin(0.7 * a + phase));
  }
  return t;
}

/// Equal sizes and equal entries (Eigen's == asserts on different sizes).
bool same(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}
bool same(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

/// Matrices [A | B].
Eigen::MatrixXd side_by_side(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd x(a.rows(), a.cols() + b.cols());
  x << a, b;
  return x;
}

}  // namespace

TEST_CASE("feature names round-trip, and parse_features keeps order, skips empty names and names an unknown one", "[pipeline]") {
  for (const auto f : pipeline::all_track_features) CHECK(pipeline::track_feature_from_string(pipeline::to_string(f)) == f);
  CHECK_FALSE(pipeline::track_feature_from_string("hof"));
  using tf = pipeline::track_feature;
  CHECK(pipeline::parse_features("tshape,kin") == std::vector<tf>{tf::tshape, tf::kin});
  CHECK(pipeline::parse_features("bkin,,pos,disp,shape,") == std::vector<tf>{tf::bkin, tf::pos, tf::disp, tf::shape});
  CHECK_THROWS_AS(pipeline::parse_features("kin,hof"), invalid_argument);
  CHECK_THROWS_WITH(pipeline::parse_features("kin,hof"), Catch::Contains("unknown feature 'hof'"));
  CHECK_THROWS_WITH(pipeline::parse_features("Kin"), Catch::Contains("unknown feature 'Kin'"));
  CHECK_THROWS_WITH(pipeline::parse_features(","), Catch::Contains("no features in ','"));
  CHECK_THROWS_WITH(pipeline::parse_features(""), Catch::Contains("no features"));
  CHECK_FALSE(pipeline::in_body_frame(tf::kin));
  CHECK_FALSE(pipeline::in_body_frame(tf::tshape));
  for (const auto f : {tf::bkin, tf::pos, tf::disp, tf::shape}) CHECK(pipeline::in_body_frame(f));
}

TEST_CASE("min_points is the largest of the features' minimum lengths and at least 4", "[pipeline]") {
  using tf = pipeline::track_feature;
  CHECK(pipeline::min_points(tf::kin) == kinematics::paper_descriptor::min_points);
  CHECK(pipeline::min_points(tf::tshape) == kinematics::displacement_shape<5>::min_points);
  CHECK(pipeline::min_points(tf::disp) == kinematics::displacement::min_points);
  CHECK(pipeline::min_points(tf::pos) == kinematics::centroid::min_points);
  const std::vector<std::string> lists{"kin", "tshape", "kin,tshape", "bkin,pos", "disp", "pos,disp,shape", "bkin,pos,disp,shape"};
  for (const auto& l : lists) {
    pipeline::feature_spec s;
    s.features = l;
    int expected = 4;
    for (const auto f : pipeline::parse_features(l)) expected = std::max(expected, pipeline::min_points(f));
    CHECK(s.min_points() == expected);
  }
  pipeline::feature_spec s;
  CHECK(s.min_points() == 4);
  s.features = "kin,tshape";
  CHECK(s.min_points() == 6);
}

TEST_CASE("the row of two features is the two single-feature rows side by side, on the same windows", "[pipeline]") {
  // Lengths 5 (too short for tshape), 9 and 40 (several windows), from different frames.
  const std::vector<trajectory> tracks{curved_track(0, 0, 5, 0.1), curved_track(1, 3, 9, 0.7), curved_track(2, 10, 40, 1.9)};
  for (const int window : {0, 8}) {
    pipeline::feature_spec s;
    s.window = window;
    s.stride = 3;
    s.features = "kin,tshape";
    const auto both = pipeline::feature_rows(s, tracks, {});
    REQUIRE(both.size() == 1);
    // The single features at the pair's common minimum length give the pair's columns exactly.
    const Eigen::MatrixXd kin = kinematics::descriptor_matrix(kinematics::make_paper_descriptor(s.kin), tracks, window, 3, 6);
    const Eigen::MatrixXd shape = kinematics::descriptor_matrix(kinematics::displacement_shape<5>{}, tracks, window, 3, 6);
    CHECK(same(both[0], side_by_side(kin, shape)));
    s.features = "tshape,kin";
    CHECK(same(pipeline::feature_rows(s, tracks, {})[0], side_by_side(shape, kin)));
    // Alone, kin keeps the 5-point track: one row more than the pair.
    s.features = "kin";
    const auto alone = pipeline::feature_rows(s, tracks, {})[0];
    CHECK(alone.rows() == kin.rows() + 1);
    CHECK(same(alone.bottomRows(kin.rows()), kin));
  }
}

TEST_CASE("body-frame features are the camera features of the tracks in the body frame", "[pipeline]") {
  const std::vector<trajectory> tracks = testing_support::skeleton_video(45);
  const auto frame = kinematics::estimate_body_frame(tracks);
  pipeline::feature_spec s;
  s.features = "bkin,pos,disp,shape,kin";
  s.window = 30;
  s.stride = 5;
  const learn::video_features v = pipeline::describe_tracks(tracks, s);
  REQUIRE(v.channels.size() == 1);
  const auto body = frame.apply(tracks);
  const int n = s.min_points();
  Eigen::MatrixXd expect(v.channels[0].rows(), 8 + 3 + 3 + 15 + 8);
  expect << kinematics::descriptor_matrix(kinematics::make_paper_descriptor(s.kin), body, 30, 5, n),
      kinematics::descriptor_matrix(kinematics::centroid{}, body, 30, 5, n),
      kinematics::descriptor_matrix(kinematics::displacement{}, body, 30, 5, n),
      kinematics::descriptor_matrix(kinematics::displacement_shape<5>{}, body, 30, 5, n),
      kinematics::descriptor_matrix(kinematics::make_paper_descriptor(s.kin), tracks, 30, 5, n);
  CHECK(v.channels[0].rows() == 20 * 4);  // 45 frames: windows at 0, 5, 10, 15
  CHECK(same(v.channels[0], expect));
  // Without body tracks, feature_rows refuses a body-frame feature instead of misaligning rows.
  CHECK_THROWS_WITH(pipeline::feature_rows(s, tracks, {}), Catch::Contains("'bkin' needs the tracks in the body frame"));
}

TEST_CASE("channel_map groups track ids, and describe_tracks describes each group on its own", "[pipeline]") {
  const pipeline::channel_map all("all");
  CHECK(all.count() == 1);
  CHECK(all.of(-5) == 0);
  CHECK(all.of(123456789) == 0);
  const pipeline::channel_map m("0-3/4-7,10/-3--1");
  REQUIRE(m.count() == 3);
  CHECK(m.of(0) == 0);
  CHECK(m.of(3) == 0);
  CHECK(m.of(4) == 1);
  CHECK(m.of(10) == 1);
  CHECK(m.of(-2) == 2);
  CHECK(m.of(8) == -1);
  CHECK(m.of(11) == -1);
  CHECK_THROWS_WITH(pipeline::channel_map("0-x"), Catch::Contains("'x' is not a finite number"));
  CHECK_THROWS_WITH(pipeline::channel_map("1.5"), Catch::Contains("'1.5' is not an integer"));
  CHECK_THROWS_WITH(pipeline::channel_map("1e300"), Catch::Contains("'1e300' is not an integer"));
  CHECK_THROWS_WITH(pipeline::channel_map("//"), Catch::Contains("no groups in '//'"));

  std::vector<trajectory> tracks;
  for (int id = 0; id < 12; ++id) tracks.push_back(curved_track(id, id, 20 + id, 0.3 * id));
  pipeline::feature_spec s;
  s.features = "kin,tshape";
  s.channels = "0-3/4-7,10";
  s.depth_sigma_frames = 2;
  const learn::video_features v = pipeline::describe_tracks(tracks, s);
  REQUIRE(v.channels.size() == 2);
  const auto smooth = kinematics::smooth_depth(tracks, 2);
  const std::vector<trajectory> g0(smooth.begin(), smooth.begin() + 4);
  const std::vector<trajectory> g1{smooth[4], smooth[5], smooth[6], smooth[7], smooth[10]};
  CHECK(same(v.channels[0], pipeline::feature_rows(s, g0, {})[0]));
  CHECK(same(v.channels[1], pipeline::feature_rows(s, g1, {})[0]));
  CHECK(v.channels[1].rows() == 5);  // tracks 8, 9 and 11 are in no channel
}

TEST_CASE("the cache key is the program's text, changes with every setting of the descriptors and only then", "[pipeline]") {
  // The keys kintraj_gesture 0.x wrote (an extraction folder's settings.txt): existing caches stay valid.
  pipeline::feature_spec dense;
  dense.features = "kin,tshape";
  dense.depth_sigma_frames = 3;
  CHECK(dense.key() ==
        "paper8|fps=30|sigma=1.5|step=0.01|vmin=0.05|hmin=0.0002|log=1|win=0:5|ch=all|feat=kin,tshape|pyr=1|zsigma=3");
  pipeline::feature_spec paper;
  paper.window = 15;
  paper.stride = 3;
  paper.normalise = true;
  CHECK(paper.key() == "paper8|fps=30|sigma=1.5|step=0.01|vmin=0.05|hmin=0.0002|log=1|win=15:3|ch=all|norm=extent,speed");
  pipeline::feature_spec skel;
  skel.window = 30;
  skel.channels = "0-3/4-7/8-11/12-19";
  skel.features = "bkin,pos,disp,shape";
  CHECK(skel.key() ==
        "paper8|fps=30|sigma=1.5|step=0.01|vmin=0.05|hmin=0.0002|log=1|win=30:5|ch=0-3/4-7/8-11/12-19|feat=bkin,pos,disp,shape|pyr=1");

  // One change of each setting: a different key, and (so the key is not wider than it needs)
  // different descriptors on the same tracks.
  const std::vector<std::function<void(pipeline::feature_spec&)>> changes{
      [](auto& s) { s.kin.fps = 25; },
      [](auto& s) { s.kin.smoothing_sigma_frames = 2; },
      [](auto& s) { s.kin.step_m = 0.02; },
      [](auto& s) { s.kin.min_speed_mps = 0.5; },
      [](auto& s) { s.kin.min_height_m = 0.01; },
      [](auto& s) { s.kin.compress_tails = false; },
      [](auto& s) { s.window = 12; },
      [](auto& s) {
        s.window = 12;
        s.stride = 3;
      },
      [](auto& s) { s.channels = "0-2/3-5"; },
      [](auto& s) { s.features = "kin"; },
      [](auto& s) { s.features = "tshape,kin"; },
      [](auto& s) { s.pyramid = 2; },
      [](auto& s) { s.normalise = true; },
      [](auto& s) { s.depth_sigma_frames = 1; },
      [](auto& s) { s.depth_sigma_frames = 0; }};
  std::vector<trajectory> tracks;
  for (int id = 0; id < 6; ++id) tracks.push_back(curved_track(id, 2 * id, 30, 0.5 * id));
  for (auto& t : tracks)
    for (std::size_t i = 0; i < t.points.size(); ++i) t.points[i].z() += i % 2 ? 0.004 : -0.004;  // depth noise to smooth
  const auto descriptors = [&](const pipeline::feature_spec& s) { return pipeline::describe_tracks(tracks, s).channels; };
  const auto base_rows = descriptors(dense);
  std::set<std::string> keys{dense.key()};
  for (std::size_t i = 0; i < changes.size(); ++i) {
    CAPTURE(i);
    pipeline::feature_spec s = dense;
    changes[i](s);
    CHECK(keys.insert(s.key()).second);  // a key no other variant has
    CHECK_FALSE(same(descriptors(s), base_rows));
  }
  // Equal settings, equal key; the classifier's settings are not part of the spec at all.
  pipeline::feature_spec copy = dense;
  CHECK(copy.key() == dense.key());
}

TEST_CASE("a saved online model's descriptors rebuilt from the kinematics headers are the pipeline's", "[pipeline]") {
  // A classifier trained in milliseconds, saved with dense-feature settings and loaded back.
  learn::classifier_params cp;
  cp.codebook.k = 8;
  cp.c_grid = {10};
  std::vector<learn::video_features> train;
  std::vector<int> y;
  for (int g = 0; g < 4; ++g)
    for (int r = 0; r < 3; ++r) {
      train.push_back({{kinematics::descriptor_matrix(kinematics::make_paper_descriptor(), testing::synthetic_gesture_video(g, 40u * g + r + 1))}});
      y.push_back(g);
    }
  std::vector<const learn::video_features*> p;
  for (const auto& x : train) p.push_back(&x);
  pipeline::online_model m;
  m.classifier = learn::bow_classifier(cp);
  m.classifier.fit(p, y, testing::synthetic_gesture_names());
  m.descriptors.kin.fps = 25;
  m.descriptors.kin.smoothing_sigma_frames = 1;
  m.descriptors.window = 12;
  m.descriptors.stride = 4;
  m.descriptors.features = "kin,tshape";
  m.descriptors.depth_sigma_frames = 2;
  const auto path = std::filesystem::temp_directory_path() / "kintraj_feature_spec_model_test.yml";
  pipeline::save_online_model(path, m);
  const pipeline::descriptor_settings d = pipeline::load_online_model(path).descriptors;
  std::filesystem::remove(path);

  const std::vector<trajectory> tracks = testing::synthetic_gesture_video(2, 77);
  // By hand: depth smoothing, then each feature on windows of at least 6 points, side by side.
  const auto smooth = kinematics::smooth_depth(tracks, 2);
  kinematics::kinematic_params k;
  k.fps = 25;
  k.smoothing_sigma_frames = 1;
  const Eigen::MatrixXd expect =
      side_by_side(kinematics::descriptor_matrix(kinematics::make_paper_descriptor(k), smooth, 12, 4, 6),
                   kinematics::descriptor_matrix(kinematics::displacement_shape<5>{}, smooth, 12, 4, 6));
  REQUIRE(expect.rows() > 10);
  const learn::video_features online = pipeline::describe_parts(tracks, d);
  REQUIRE(online.channels.size() == 1);
  CHECK(same(online.channels[0], expect));
  // kintraj_gesture's path (describe_tracks of the same spec) gives the same rows.
  CHECK(same(pipeline::describe_tracks(tracks, d.spec()).channels, online.channels));
  CHECK(d.spec().key() ==
        "paper8|fps=25|sigma=1|step=0.01|vmin=0.05|hmin=0.0002|log=1|win=12:4|ch=all|feat=kin,tshape|pyr=1|zsigma=2");
  // Online models refuse the body-frame features, which dense tracks cannot have.
  pipeline::descriptor_settings bad = d;
  bad.features = "kin,shape";
  CHECK_THROWS_WITH(pipeline::describe_parts(tracks, bad), Catch::Contains("'shape' needs skeleton joints"));
}

TEST_CASE("a temporal pyramid's cells, weighted by channel_weights, classify as well as the whole tracks", "[pipeline]") {
  // The --pyramid defect: every channel adds a unit-mean term to the chi2 kernel's sum, so
  // 2^L - 1 unweighted cells per group made the kernel's values e^-(cells) and the SVM
  // predict one class (MSRC-12: 22.3% against 91.3%).  channel_weights makes a group's
  // cells weigh as one channel.
  pipeline::feature_spec s;
  s.window = 15;
  s.stride = 5;
  s.pyramid = 4;  // 15 cells
  CHECK(s.channel_weights() == std::vector<double>(15, 1.0 / 15));
  s.channels = "0-5/6-20";
  CHECK(s.channel_weights().size() == 30);
  s.channels = "all";
  s.pyramid = 1;
  CHECK(s.channel_weights() == std::vector<double>{1.0});
  s.pyramid = 4;

  std::vector<learn::video_features> videos;
  std::vector<int> labels;
  std::vector<std::string> subjects;
  for (int r = 0; r < 4; ++r)
    for (int g = 0; g < 4; ++g) {
      videos.push_back(pipeline::describe_tracks(testing::synthetic_gesture_video(g, 1000u + 10u * r + g), s));
      labels.push_back(g);
      subjects.push_back("s" + std::to_string(r));
    }
  REQUIRE(videos.front().channels.size() == 15);
  learn::classifier_params c;
  c.codebook.k = 8;
  c.c_grid = {10};
  c.channel_weights = s.channel_weights();
  const auto folds = learn::make_folds(learn::protocol::parse("loso"), subjects, labels, 1);
  const auto r = learn::cross_validate(videos, labels, testing::synthetic_gesture_names(), folds, c);
  std::size_t right = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) right += r.predicted[i] == labels[i];
  CHECK(right >= 12);  // of 16; chance is 4
  c.channel_weights.pop_back();
  std::vector<const learn::video_features*> p;
  for (const auto& v : videos) p.push_back(&v);
  learn::bow_classifier wrong(c);
  CHECK_THROWS_WITH(wrong.fit(p, labels, testing::synthetic_gesture_names()), Catch::Contains("14 channel weights for 15 channels"));
}

TEST_CASE("the descriptors of mirrored tracks are the descriptors times the spec's mirror parity", "[pipeline]") {
  // The law of feature_spec::mirror_parity, on the settings it is defined for: kin and tshape,
  // whole tracks or windows, with a pyramid, depth smoothing and the motion normaliser.
  const auto tracks = testing::synthetic_gesture_video(2, 77u);
  REQUIRE(tracks.size() > 5);
  for (int variant = 0; variant < 4; ++variant) {
    pipeline::feature_spec s;
    s.features = variant == 1 ? "kin" : variant == 2 ? "tshape" : "kin,tshape";
    s.depth_sigma_frames = variant == 0 ? 3 : 0;
    s.normalise = variant == 3;
    if (variant >= 2) s.window = 15, s.stride = 5, s.pyramid = 2;
    const auto parity = s.mirror_parity();
    REQUIRE(parity.has_value());
    const auto a = pipeline::describe_tracks(tracks, s), b = pipeline::describe_tracks(kinematics::mirror_x(tracks), s);
    REQUIRE(parity->size() == a.channels.size());
    REQUIRE(b.channels.size() == a.channels.size());
    bool some_negated = false;
    for (std::size_t c = 0; c < a.channels.size(); ++c) {
      REQUIRE(a.channels[c].rows() > 0);
      REQUIRE(b.channels[c].rows() == a.channels[c].rows());
      REQUIRE((*parity)[c].size() == a.channels[c].cols());
      const Eigen::MatrixXd expected = a.channels[c] * (*parity)[c].asDiagonal();
      INFO("variant " << variant << ", channel " << c);
      CHECK((b.channels[c] - expected).cwiseAbs().maxCoeff() <= 1e-9);
      // the sign pattern is not vacuous: the negated columns are not all zero
      for (Eigen::Index j = 0; j < a.channels[c].cols(); ++j)
        if ((*parity)[c](j) < 0 && a.channels[c].col(j).cwiseAbs().maxCoeff() > 1e-6) some_negated = true;
    }
    CHECK(some_negated);
  }
  pipeline::feature_spec body;
  body.features = "kin,shape";
  CHECK_FALSE(body.mirror_parity().has_value());
  pipeline::feature_spec groups;
  groups.channels = "0-3/4-7";
  CHECK_FALSE(groups.mirror_parity().has_value());
  groups.channels = "0-7";
  CHECK(groups.mirror_parity().has_value());
}
