#include <kintraj/pipeline/evaluation.hpp>

#include <kintraj/testing/synthetic_gestures.hpp>

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace kintraj;

namespace {

/// 3 subjects x 2 gestures x 2 videos of the paper's descriptor (one channel).
struct evaluation_set {
  std::vector<learn::video_features> videos;
  std::vector<int> labels;
  std::vector<std::string> subjects, classes{"circle", "swipe"};
  evaluation_set() {
    std::uint64_t seed = 1;
    for (const std::string s : {"s1", "s2", "s3"})
      for (int g = 0; g < 2; ++g)
        for (int r = 0; r < 2; ++r) {
          videos.push_back({{kinematics::descriptor_matrix(kinematics::make_paper_descriptor(), testing::synthetic_gesture_video(g, seed++))}});
          labels.push_back(g);
          subjects.push_back(s);
        }
  }
};

learn::classifier_params evaluation_classifier() {
  learn::classifier_params c;
  c.codebook.k = 6;
  c.codebook.seed = 3;
  c.c_grid = {1};
  return c;
}

}  // namespace

TEST_CASE("report_params records the settings in kintraj_gesture's order, as JSON literals", "[pipeline]") {
  learn::classifier_params c;
  c.codebook.k = 100;
  c.codebook.seed = 7;
  c.kernel = learn::kernel_type::rbf;
  c.encoding = bow::assignment::soft;
  pipeline::feature_spec s;
  s.window = 30;
  s.channels = "0-3/4-7";
  s.pyramid = 2;
  const auto p = pipeline::report_params("skeleton", c, s);
  std::vector<std::string> keys;
  for (const auto& [k, v] : p) keys.push_back(k);
  CHECK(keys == std::vector<std::string>{"preset", "codebook", "kernel", "encoding", "window", "stride", "channels", "features",
                                         "depth_sigma_frames", "pyramid", "step_m", "sigma_frames", "fps", "seed"});
  CHECK(p[0].second == "\"skeleton\"");
  CHECK(p[1].second == "100");
  CHECK(p[2].second == "\"rbf\"");
  CHECK(p[3].second == "\"soft\"");
  CHECK(p[4].second == "30");
  CHECK(p[6].second == "\"0-3/4-7\"");
  CHECK(p[9].second == "2");
  CHECK(p[13].second == "7");
  // mirror copies, when on or select, after the classifier's settings
  c.mirror = learn::mirror_copies::select;
  const auto m = pipeline::report_params("dense", c, s);
  REQUIRE(m.size() == p.size() + 1);
  CHECK(m[4].first == "mirror");
  CHECK(m[4].second == "\"select\"");
}

TEST_CASE("evaluate is cross_validate on the folds with the report per video, or per (fold, video) for train:K", "[pipeline]") {
  const evaluation_set d;
  const auto c = evaluation_classifier();
  for (const std::string spec : {"loso", "train:2"}) {
    const auto proto = learn::protocol::parse(spec);
    const auto folds = learn::make_folds(proto, d.subjects, d.labels, c.codebook.seed);
    const auto e = pipeline::evaluate(d.videos, d.labels, d.subjects, d.classes, proto, folds, c, {{"k", "6"}});
    const auto r = learn::cross_validate(d.videos, d.labels, d.classes, folds, c);
    CHECK(e.outcome.predicted == r.predicted);
    CHECK(e.outcome.fingerprints == r.fingerprints);
    CHECK(e.report.protocol == spec);
    REQUIRE(e.report.params.size() == 1);
    if (spec == "loso") {
      CHECK_FALSE(e.by_fold);
      CHECK(e.report.n_videos == d.videos.size());
    } else {
      // train:2 of 3 subjects: 3 folds, each testing the 4 videos of the third; the report
      // counts the (fold, video) pairs.
      CHECK(e.by_fold);
      std::size_t pairs = 0;
      for (const auto& f : folds) pairs += f.test.size();
      CHECK(e.report.n_videos == pairs);
    }
  }
}

TEST_CASE("the per-fold table names the tested subjects, and its csv and summary agree with the outcome", "[pipeline]") {
  learn::cv_outcome r;
  r.per_fold = {{"s1+s2", {}, 3, 0.75}, {"s1+s3", {}, 2, 0.5}, {"s2+s3", {}, 4, 1.0}};
  std::vector<learn::fold> folds(3);
  folds[0].test = {4, 5, 6, 7};
  folds[1].test = {2, 3, 0, 1};
  folds[2].test = {0, 1, 8, 9};
  const std::vector<std::string> subjects = {"s3", "s3", "s2", "s2", "s3", "s3", "s3", "s3", "s1", "s1"};
  const auto rows = pipeline::fold_table(r, folds, subjects);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].tested_on == "s3");
  CHECK(rows[1].tested_on == "s2+s3");
  CHECK(rows[2].tested_on == "s1+s3");
  CHECK(rows[1].videos == 4);
  CHECK(rows[1].correct == 2);
  CHECK(pipeline::fold_table_csv(rows) ==
        "fold,tested_on,videos,correct,accuracy\ns1+s2,s3,4,3,0.75\ns1+s3,s2+s3,4,2,0.5\ns2+s3,s1+s3,4,4,1\n");
  const auto s = pipeline::summarise(r);
  CHECK(s.mean == Approx(0.75));
  CHECK(s.min == 0.5);
  CHECK(s.max == 1.0);
  CHECK(pipeline::reports_by_fold(learn::protocol::parse("train:2"), folds));
  CHECK(pipeline::reports_by_fold(learn::protocol::parse("loso"), folds));  // the folds above overlap
  CHECK_FALSE(pipeline::reports_by_fold(learn::protocol::parse("loso"), {folds[0], folds[2]}));
}
