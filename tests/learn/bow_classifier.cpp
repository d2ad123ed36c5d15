#include "kintraj/learn/bow_classifier.hpp"

#include <fstream>
#include <iterator>
#include <string>

#include <catch2/catch.hpp>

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
