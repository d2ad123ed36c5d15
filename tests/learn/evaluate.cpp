#include "kintraj/learn/evaluate.hpp"

#include <catch2/catch.hpp>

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
