#include "kintraj/learn/evaluate.hpp"

#include <catch2/catch.hpp>

#include "kintraj/kinematics/mirror.hpp"
#include "learn/synthetic_data.hpp"

using namespace kintraj::learn;
using namespace kintraj::testing_support;

TEST_CASE("no leakage: changing the test videos does not change a fold's model", "[learn]") {
  auto d = synthetic_descriptors(3, 2, 7);
  const auto folds = make_folds(protocol::parse("loso"), d.subjects, d.labels);
  REQUIRE(folds.size() == 3);
  const auto p = small_params();
  const auto a = cross_validate(d.videos, d.labels, d.classes, folds, p);
  // scramble every descriptor of subject p0 (the test set of fold 0, training data of folds 1, 2)
  for (std::size_t i : folds[0].test) d.videos[i].channels[0] = 3.0 * d.videos[i].channels[0].array() + 1.0;
  const auto b = cross_validate(d.videos, d.labels, d.classes, folds, p);
  CHECK(a.fingerprints[0] == b.fingerprints[0]);
  CHECK(a.fingerprints[1] != b.fingerprints[1]);  // the check is sensitive: where p0 trains, the model moves
  CHECK(a.fingerprints[2] != b.fingerprints[2]);
}

TEST_CASE("cross-validation predicts every video once and well above chance", "[learn]") {
  const auto d = synthetic_descriptors(4, 3, 9);
  const auto folds = make_folds(protocol::parse("loso"), d.subjects, d.labels);
  std::size_t calls = 0;
  const auto r = cross_validate(d.videos, d.labels, d.classes, folds, small_params(), [&](std::size_t done, std::size_t total) {
    CHECK(done == ++calls);
    CHECK(total == 4);
  });
  CHECK(calls == 4);
  int hits = 0;
  for (std::size_t i = 0; i < d.videos.size(); ++i) {
    REQUIRE(r.predicted[i] >= 0);
    hits += r.predicted[i] == d.labels[i];
  }
  CHECK(hits >= 0.8 * static_cast<double>(d.videos.size()));
}

TEST_CASE("per-fold outcomes: accuracy is the fraction of the fold's test videos predicted right", "[learn]") {
  const auto d = synthetic_descriptors(4, 2, 5);
  const auto folds = make_folds(protocol::parse("train:2"), d.subjects, d.labels);  // C(4, 2) = 6 overlapping folds
  REQUIRE(folds.size() == 6);
  const auto r = cross_validate(d.videos, d.labels, d.classes, folds, small_params());
  REQUIRE(r.per_fold.size() == folds.size());
  std::size_t pairs = 0;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    const auto& o = r.per_fold[f];
    CHECK(o.name == folds[f].name);
    REQUIRE(o.predicted.size() == folds[f].test.size());
    std::size_t right = 0;
    for (std::size_t j = 0; j < o.predicted.size(); ++j) {
      CHECK(o.predicted[j] >= 0);
      CHECK(o.predicted[j] < static_cast<int>(d.classes.size()));
      right += o.predicted[j] == d.labels[folds[f].test[j]];
    }
    CHECK(o.correct == right);
    CHECK(o.accuracy == Approx(static_cast<double>(right) / static_cast<double>(folds[f].test.size())));
    pairs += folds[f].test.size();
  }
  // fold 0 refitted by hand predicts what its outcome says (an overlapping fold is not overwritten there)
  std::vector<const video_features*> train;
  std::vector<int> y;
  for (std::size_t i : folds[0].train) train.push_back(&d.videos[i]), y.push_back(d.labels[i]);
  bow_classifier model(small_params());
  model.fit(train, y, d.classes);
  for (std::size_t j = 0; j < folds[0].test.size(); ++j) CHECK(model.predict(d.videos[folds[0].test[j]]).label == r.per_fold[0].predicted[j]);
  // the per-video predictions keep the last fold that tested each video
  std::vector<int> last(d.videos.size(), -1);
  for (std::size_t f = 0; f < folds.size(); ++f)
    for (std::size_t j = 0; j < folds[f].test.size(); ++j) last[folds[f].test[j]] = r.per_fold[f].predicted[j];
  CHECK(last == r.predicted);
  // pooling flattens every (fold, test video) pair in fold order
  const auto p = pool(r, folds, d.labels, d.subjects);
  REQUIRE(p.truth.size() == pairs);
  CHECK(p.predicted.size() == pairs);
  CHECK(p.subjects.size() == pairs);
  CHECK(p.subjects.front() == d.subjects[folds.front().test.front()]);
  CHECK(p.predicted.back() == r.per_fold.back().predicted.back());
  auto wrong = folds;
  wrong.pop_back();
  CHECK_THROWS_AS(pool(r, wrong, d.labels, d.subjects), kintraj::invalid_argument);
}

TEST_CASE("leave one subject out: per-fold results agree with the per-video predictions", "[learn]") {
  const auto d = synthetic_descriptors(3, 2, 11);
  const auto folds = make_folds(protocol::parse("loso"), d.subjects, d.labels);
  const auto r = cross_validate(d.videos, d.labels, d.classes, folds, small_params());
  REQUIRE(r.per_fold.size() == 3);
  for (std::size_t f = 0; f < folds.size(); ++f) {
    REQUIRE(r.per_fold[f].predicted.size() == folds[f].test.size());
    int right = 0;
    for (std::size_t j = 0; j < folds[f].test.size(); ++j) {
      CHECK(r.per_fold[f].predicted[j] == r.predicted[folds[f].test[j]]);
      right += r.predicted[folds[f].test[j]] == d.labels[folds[f].test[j]];
    }
    CHECK(r.per_fold[f].accuracy == Approx(right / static_cast<double>(folds[f].test.size())));
  }
  const auto p = pool(r, folds, d.labels, d.subjects);
  CHECK(p.truth.size() == d.videos.size());
}

TEST_CASE("cross-validation on a thread per fold gives the outcome of the folds one after another", "[learn]") {
  // The folds run on the next free OpenMP thread: any state a fold's fit shared with another
  // (an RNG, a buffer) or a result gathered into the wrong fold would show as a difference.
  const auto d = synthetic_descriptors(5, 3, 13);
  const auto folds = make_folds(protocol::parse("loso"), d.subjects, d.labels);
  REQUIRE(folds.size() == 5);
  const auto p = small_params();
  const auto serial = cross_validate(d.videos, d.labels, d.classes, folds, p, {}, false);
  const auto team = cross_validate(d.videos, d.labels, d.classes, folds, p, {}, true);
  CHECK(team.predicted == serial.predicted);
  CHECK(team.scores == serial.scores);
  CHECK(team.fingerprints == serial.fingerprints);
  CHECK(team.chosen_c == serial.chosen_c);
  CHECK(team.notes == serial.notes);
  REQUIRE(team.per_fold.size() == serial.per_fold.size());
  for (std::size_t f = 0; f < folds.size(); ++f) {
    CHECK(team.per_fold[f].name == folds[f].name);
    CHECK(team.per_fold[f].name == serial.per_fold[f].name);
    CHECK(team.per_fold[f].predicted == serial.per_fold[f].predicted);
    CHECK(team.per_fold[f].correct == serial.per_fold[f].correct);
  }
  // the folds' models differ (each trains on other people), so a mix-up could not pass unseen
  CHECK(serial.fingerprints[0] != serial.fingerprints[1]);
}

TEST_CASE("cross-validation refuses a fold without training or test videos before fitting any", "[learn]") {
  const auto d = synthetic_descriptors(3, 2, 7);
  auto folds = make_folds(protocol::parse("loso"), d.subjects, d.labels);
  folds.back().test.clear();
  std::size_t calls = 0;
  CHECK_THROWS_AS(cross_validate(d.videos, d.labels, d.classes, folds, small_params(), [&](std::size_t, std::size_t) { ++calls; }),
                  kintraj::invalid_argument);
  CHECK(calls == 0);
}

TEST_CASE("cross-validation hands each fold its training videos' groups, for mirror select", "[learn]") {
  const auto d = synthetic_descriptors(4, 1, 8);
  const auto folds = make_folds(protocol::parse("loso"), d.subjects, d.labels);
  auto p = small_params();
  p.mirror = mirror_copies::select;
  p.mirror_parity = {kintraj::kinematics::mirror_parity<kintraj::kinematics::paper_descriptor>()};
  const auto r = cross_validate(d.videos, d.labels, d.classes, folds, p, {}, true, d.subjects);
  std::size_t said = 0;
  for (const auto& n : r.notes) said += n.find("leave-one-group-out over 3 groups") != std::string::npos;
  CHECK(said == folds.size());  // each fold of 4 subjects trains on 3
  // without groups, select cannot run: the first failing fold's error, after all folds
  CHECK_THROWS_WITH(cross_validate(d.videos, d.labels, d.classes, folds, p), Catch::Contains("needs the training videos' groups"));
  CHECK_THROWS_WITH(cross_validate(d.videos, d.labels, d.classes, folds, p, {}, true, {"s"}), Catch::Contains("1 groups for 16 videos"));
}
