#include "kintraj/learn/bow_classifier.hpp"

#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "kintraj/kinematics/mirror.hpp"
#include "learn/synthetic_data.hpp"
#include "test_support.hpp"

using namespace kintraj::learn;
using namespace kintraj::testing_support;

namespace {
std::vector<const video_features*> pointers(const synthetic_set& s, int from, int to) {
  std::vector<const video_features*> p;
  for (int i = from; i < to; ++i) p.push_back(&s.videos[static_cast<std::size_t>(i)]);
  return p;
}
}  // namespace

TEST_CASE("the classifier learns synthetic gestures of new subjects well above chance", "[learn]") {
  const auto train = synthetic_descriptors(3, 4, 1), test = synthetic_descriptors(1, 5, 2);
  for (kernel_type k : {kernel_type::chi2, kernel_type::linear}) {
    auto p = small_params();
    p.kernel = k;
    bow_classifier m(p);
    m.fit(pointers(train, 0, static_cast<int>(train.videos.size())), train.labels, train.classes);
    int hits = 0;
    for (std::size_t i = 0; i < test.videos.size(); ++i) {
      const auto pr = m.predict(test.videos[i]);
      REQUIRE(pr.scores.size() == 4);
      hits += pr.label == test.labels[i];
    }
    CHECK(hits >= 16);  // of 20; chance is 5
  }
}

TEST_CASE("a saved model predicts exactly as the fitted one", "[learn]") {
  const auto d = synthetic_descriptors(2, 3, 4);
  auto p = small_params();
  p.encoding = kintraj::bow::assignment::soft;
  bow_classifier m(p);
  m.fit(pointers(d, 0, static_cast<int>(d.videos.size())), d.labels, d.classes);
  temp_dir tmp;
  m.save(tmp / "model.yml", [](cv::FileStorage& fs) { fs << "note" << "hello"; });
  std::string note;
  const auto r = bow_classifier::load(tmp / "model.yml", [&](const cv::FileStorage& fs) { note = static_cast<std::string>(fs["note"]); });
  CHECK(note == "hello");
  CHECK(r.class_names() == d.classes);
  CHECK(r.fingerprint() == m.fingerprint());
  for (const auto& v : d.videos) CHECK((r.predict(v).scores - m.predict(v).scores).cwiseAbs().maxCoeff() < 1e-5);
  // The encoding key: an unknown name is refused naming the file and the name; none (models
  // written before the soft assignment) reads as hard.
  std::string text;
  {
    std::ifstream in(tmp / "model.yml");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto at = text.find("encoding: soft");
  REQUIRE(at != std::string::npos);
  std::string fuzzy = text, old = text;
  fuzzy.replace(at, 14, "encoding: fuzzy");
  old.replace(at, 14, "");
  std::ofstream(tmp / "fuzzy.yml") << fuzzy;
  std::ofstream(tmp / "old.yml") << old;
  CHECK_THROWS_WITH(bow_classifier::load(tmp / "fuzzy.yml"), Catch::Contains("fuzzy.yml") && Catch::Contains("'fuzzy'"));
  CHECK(bow_classifier::load(tmp / "old.yml").params().encoding == kintraj::bow::assignment::hard);
  std::ofstream(tmp / "bad.yml") << "%YAML:1.0\nfoo: 1\n";
  CHECK_THROWS_AS(bow_classifier::load(tmp / "bad.yml"), kintraj::file_error);
  CHECK_THROWS_AS(bow_classifier::load(tmp / "missing.yml"), kintraj::file_error);
}

TEST_CASE("the fisher encoding learns new subjects, uses the linear kernel and saves its mixtures", "[learn]") {
  const auto train = synthetic_descriptors(3, 4, 1), test = synthetic_descriptors(1, 5, 2);
  auto p = small_params();
  p.encoding = kintraj::bow::assignment::fisher;
  p.mixture.k = 4;
  bow_classifier m(p);
  m.fit(pointers(train, 0, static_cast<int>(train.videos.size())), train.labels, train.classes);
  // chi2 (small_params' kernel) is no kernel for signed vectors: served by the linear one, noted.
  CHECK(m.params().kernel == kernel_type::linear);
  REQUIRE(!m.notes().empty());
  CHECK_THAT(m.notes().front(), Catch::Contains("linear"));
  REQUIRE(m.mixture(0).size() == 4);
  const Eigen::VectorXd h = m.histogram(test.videos.front());
  CHECK(h.size() == 4 * (2 * m.mixture(0).dimension() + 1) * m.channel_count());
  CHECK(h.norm() == Approx(std::sqrt(static_cast<double>(m.channel_count()))));  // unit per channel
  int hits = 0;
  for (std::size_t i = 0; i < test.videos.size(); ++i) hits += m.predict(test.videos[i]).label == test.labels[i];
  CHECK(hits >= 16);  // of 20; chance is 5
  temp_dir tmp;
  m.save(tmp / "fisher.yml");
  const auto r = bow_classifier::load(tmp / "fisher.yml");
  CHECK(r.params().encoding == kintraj::bow::assignment::fisher);
  CHECK(r.params().mixture.k == 4);
  CHECK(r.fingerprint() == m.fingerprint());
  for (const auto& v : test.videos) CHECK((r.predict(v).scores - m.predict(v).scores).cwiseAbs().maxCoeff() < 1e-5);
  // A second fit with the same parameters is the same model (EM's generator is seeded).
  bow_classifier again(p);
  again.fit(pointers(train, 0, static_cast<int>(train.videos.size())), train.labels, train.classes);
  CHECK(again.fingerprint() == m.fingerprint());
}

TEST_CASE("the classifier rejects inconsistent training sets", "[learn]") {
  const auto d = synthetic_descriptors(1, 2, 5);
  bow_classifier m(small_params());
  CHECK_THROWS_AS(m.fit({}, {}, d.classes), kintraj::invalid_argument);
  video_features two{{d.videos[0].channels[0], d.videos[0].channels[0]}};
  CHECK_THROWS_AS(m.fit({&d.videos[0], &two}, {0, 1}, d.classes), kintraj::invalid_argument);
  video_features empty{{Eigen::MatrixXd(0, 8)}};
  CHECK_THROWS_AS(m.fit({&empty}, {0}, d.classes), kintraj::invalid_argument);
}

TEST_CASE("a codebook clamped to the descriptors there are is noted, one that is not is silent", "[learn]") {
  const auto d = synthetic_descriptors(1, 2, 5);
  Eigen::Index rows = 0;
  for (const auto& v : d.videos) rows += v.channels[0].rows();
  std::vector<const video_features*> all;
  std::vector<int> labels;
  for (std::size_t i = 0; i < d.videos.size(); ++i) all.push_back(&d.videos[i]), labels.push_back(d.labels[i]);
  bow_classifier fits(small_params(static_cast<int>(rows)));
  fits.fit(all, labels, d.classes);
  CHECK(fits.notes().empty());
  bow_classifier clamped(small_params(static_cast<int>(rows) + 50));
  clamped.fit(all, labels, d.classes);
  REQUIRE(clamped.notes().size() == 1);
  CHECK_THAT(clamped.notes().front(), Catch::Contains("has " + std::to_string(rows) + " words, not " + std::to_string(rows + 50)));
  clamped.fit(all, labels, d.classes);
  CHECK(clamped.notes().size() == 1);  // a refit starts afresh
}

namespace {

// Descriptor-space videos for the mirror tests: 2-D rows (x, y) around a class centre, the
// parity (-1, +1) (x is negated by a mirror).  `left` mirrors the centre (a left-handed person).
struct plane_set {
  std::vector<video_features> videos;
  std::vector<int> labels;
  std::vector<std::string> groups;
};

void add_videos(plane_set& s, const std::vector<Eigen::Vector2d>& centres, const std::string& group, bool left, unsigned seed,
                int per_class = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.15);
  for (std::size_t c = 0; c < centres.size(); ++c)
    for (int r = 0; r < per_class; ++r) {
      Eigen::MatrixXd X(25, 2);
      for (Eigen::Index i = 0; i < X.rows(); ++i) X.row(i) << (left ? -1 : 1) * centres[c].x() + noise(rng), centres[c].y() + noise(rng);
      s.videos.push_back({{X}});
      s.labels.push_back(static_cast<int>(c));
      s.groups.push_back(group);
    }
}

std::vector<const video_features*> all_of(const plane_set& s) {
  std::vector<const video_features*> p;
  for (const auto& v : s.videos) p.push_back(&v);
  return p;
}

classifier_params mirror_params(mirror_copies m) {
  auto p = small_params(8);
  p.encoding = kintraj::bow::assignment::soft;  // the dense preset's: a video far from every word still votes
  p.mirror = m;
  p.mirror_parity = {(Eigen::VectorXd(2) << -1, 1).finished()};
  return p;
}

const std::vector<Eigen::Vector2d> handed{{1, 0}, {0, 1}, {0, -1}};  // class 0's mirror image is no class
const std::vector<std::string> three{"a", "b", "c"};

}  // namespace

TEST_CASE("mirror copies on train as the videos and their mirror images given side by side", "[learn]") {
  // The images are made in descriptor space: each channel times its parity.  With one C (no
  // search) and the same order, the model equals one trained on the images given explicitly.
  const auto d = synthetic_descriptors(2, 2, 11);
  auto p = small_params();
  p.c_grid = {10};
  p.mirror = mirror_copies::on;
  p.mirror_parity = {kintraj::kinematics::mirror_parity<kintraj::kinematics::paper_descriptor>()};
  std::vector<video_features> images;
  for (const auto& v : d.videos) images.push_back({{v.channels[0] * p.mirror_parity[0].asDiagonal()}});
  std::vector<const video_features*> both;
  std::vector<int> y;
  for (const auto& v : d.videos) both.push_back(&v);
  for (const auto& v : images) both.push_back(&v);
  y = d.labels;
  y.insert(y.end(), d.labels.begin(), d.labels.end());
  bow_classifier on(p);
  on.fit(pointers(d, 0, static_cast<int>(d.videos.size())), d.labels, d.classes);
  CHECK(on.mirrored());
  auto q = p;
  q.mirror = mirror_copies::off;
  bow_classifier explicit_images(q);
  explicit_images.fit(both, y, d.classes);
  CHECK_FALSE(explicit_images.mirrored());
  CHECK(on.fingerprint() == explicit_images.fingerprint());
  // and not the model of the videos alone
  bow_classifier off(q);
  off.fit(pointers(d, 0, static_cast<int>(d.videos.size())), d.labels, d.classes);
  CHECK(off.fingerprint() != on.fingerprint());
  // the flag is saved with the model
  temp_dir tmp;
  on.save(tmp / "m.yml");
  CHECK(bow_classifier::load(tmp / "m.yml").mirrored());
  off.save(tmp / "off.yml");
  CHECK_FALSE(bow_classifier::load(tmp / "off.yml").mirrored());
}

TEST_CASE("mirror copies teach right-handed examples to a left-handed person", "[learn]") {
  plane_set train, test;
  for (int g = 0; g < 3; ++g) add_videos(train, handed, "r" + std::to_string(g), false, 10u + static_cast<unsigned>(g));
  add_videos(test, handed, "left", true, 99u);
  auto accuracy = [&](const bow_classifier& m) {
    int hits = 0;
    for (std::size_t i = 0; i < test.videos.size(); ++i) hits += m.predict(test.videos[i]).label == test.labels[i];
    return hits;
  };
  bow_classifier off(mirror_params(mirror_copies::off)), on(mirror_params(mirror_copies::on));
  off.fit(all_of(train), train.labels, three);
  on.fit(all_of(train), train.labels, three);
  CHECK(accuracy(on) == 9);  // of 9
  CHECK(accuracy(off) <= 6);  // class 0's mirror image is far from every class-0 word
}

TEST_CASE("mirror select takes the copies when a training person is left-handed, not when the classes are mirror pairs", "[learn]") {
  plane_set mixed;  // three right-handed people and one left-handed
  for (int g = 0; g < 3; ++g) add_videos(mixed, handed, "r" + std::to_string(g), false, 20u + static_cast<unsigned>(g));
  add_videos(mixed, handed, "l", true, 30u);
  bow_classifier m(mirror_params(mirror_copies::select));
  m.fit(all_of(mixed), mixed.labels, three, mixed.groups);
  CHECK(m.mirrored());
  REQUIRE_FALSE(m.notes().empty());
  CHECK_THAT(m.notes().back(), Catch::StartsWith("mirror copies on: leave-one-group-out over 4 groups scored 100.0% with them"));

  // Classes 0 and 1 are each other's mirror image (a clockwise and a counter-clockwise circle):
  // the copies would make them one, and select leaves them off.
  plane_set chiral;
  const std::vector<Eigen::Vector2d> pairs{{1, 0.5}, {-1, 0.5}, {0, -1}};
  for (int g = 0; g < 4; ++g) add_videos(chiral, pairs, "p" + std::to_string(g), false, 40u + static_cast<unsigned>(g));
  bow_classifier c(mirror_params(mirror_copies::select));
  c.fit(all_of(chiral), chiral.labels, three, chiral.groups);
  CHECK_FALSE(c.mirrored());
  REQUIRE_FALSE(c.notes().empty());
  CHECK_THAT(c.notes().back(), Catch::StartsWith("mirror copies off"));
  CHECK_THAT(c.notes().back(), Catch::EndsWith("100.0% without"));
  // off is the model of mirror off
  bow_classifier plain(mirror_params(mirror_copies::off));
  plain.fit(all_of(chiral), chiral.labels, three);
  CHECK(plain.fingerprint() == c.fingerprint());

  // fewer than 3 groups: off, said
  plane_set two;
  for (int g = 0; g < 2; ++g) add_videos(two, handed, "t" + std::to_string(g), g == 1, 50u + static_cast<unsigned>(g));
  bow_classifier t(mirror_params(mirror_copies::select));
  t.fit(all_of(two), two.labels, three, two.groups);
  CHECK_FALSE(t.mirrored());
  REQUIRE(t.notes().size() == 1);
  CHECK_THAT(t.notes().front(), Catch::Contains("select needs at least 3 groups"));
}

TEST_CASE("mirror copies refuse a missing or misshapen parity and select refuses to run without groups", "[learn]") {
  plane_set s;
  for (int g = 0; g < 3; ++g) add_videos(s, handed, "g" + std::to_string(g), false, 60u + static_cast<unsigned>(g), 1);
  auto p = mirror_params(mirror_copies::on);
  p.mirror_parity.clear();
  CHECK_THROWS_WITH(bow_classifier(p).fit(all_of(s), s.labels, three), Catch::Contains("a parity per channel (0 given for 1 channels"));
  p.mirror_parity = {Eigen::VectorXd::Ones(3)};
  CHECK_THROWS_WITH(bow_classifier(p).fit(all_of(s), s.labels, three), Catch::Contains("channel 0 has 2 columns, its mirror parity 3"));
  p.mirror_parity = {(Eigen::VectorXd(2) << -1, 0.5).finished()};
  CHECK_THROWS_WITH(bow_classifier(p).fit(all_of(s), s.labels, three), Catch::Contains("not +1 or -1"));
  CHECK_THROWS_WITH(bow_classifier(mirror_params(mirror_copies::select)).fit(all_of(s), s.labels, three),
                    Catch::Contains("needs the training videos' groups"));
  CHECK_THROWS_WITH(bow_classifier(mirror_params(mirror_copies::select)).fit(all_of(s), s.labels, three, {"a"}),
                    Catch::Contains("1 groups for 9 videos"));
  CHECK(mirror_copies_from_string(to_string(mirror_copies::select)) == mirror_copies::select);
  CHECK(mirror_copies_from_string("on") == mirror_copies::on);
  CHECK_THROWS_WITH(mirror_copies_from_string("both"), Catch::Contains("unknown mirror mode 'both'"));
}
