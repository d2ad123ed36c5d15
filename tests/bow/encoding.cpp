#include "kintraj/bow/encoding.hpp"

#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "kintraj/bow/kmeans.hpp"

using namespace kintraj::bow;

namespace {
kmeans_codebook three_words() {
  Eigen::MatrixXd C(3, 2);
  C << 0, 0, 1, 0, 0, 1;
  return kmeans_codebook::from_centroids(C);
}
}  // namespace

TEST_CASE("hard histograms count nearest words and sum to one", "[bow]") {
  const auto cb = three_words();
  Eigen::MatrixXd X(4, 2);
  X << 0.1, 0, 0.9, 0.1, 0.8, -0.1, 0.1, 0.7;
  const Eigen::VectorXd h = hard_histogram(cb, X);
  CHECK(h.sum() == Approx(1));
  CHECK(h(0) == Approx(0.25));
  CHECK(h(1) == Approx(0.5));
  CHECK(h(2) == Approx(0.25));
  CHECK(hard_histogram(cb, Eigen::MatrixXd(0, 2)).isZero());
}

TEST_CASE("soft histograms sum to one and tend to hard ones as sigma shrinks", "[bow]") {
  const auto cb = three_words();
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.4, 0.5);
  Eigen::MatrixXd X(50, 2);
  for (Eigen::Index i = 0; i < 50; ++i) X.row(i) << g(rng), g(rng);
  for (double s : {0.05, 0.5, 5.0}) CHECK(soft_histogram(cb, X, s).sum() == Approx(1));
  CHECK((soft_histogram(cb, X, 1e-3) - hard_histogram(cb, X)).cwiseAbs().maxCoeff() < 0.02);
  const Eigen::VectorXd wide = soft_histogram(cb, X, 1e3);
  CHECK((wide.array() - 1.0 / 3).abs().maxCoeff() < 1e-3);
  CHECK_THROWS_AS(soft_histogram(cb, X, 0), kintraj::invalid_argument);
}

TEST_CASE("few descriptors: soft histograms tell two populations apart better than hard ones", "[bow]") {
  // Why the dense preset votes softly (pipeline::video_descriptor_params::default_encoding): a
  // video with a handful of tracks (a far or small person) gives a histogram of a few isolated
  // words.  Words on a 2-D lattice (spacing 1); two populations, Gaussians whose means are half
  // a word apart; population histograms from 20,000 draws each; then 1000 small samples of 8
  // draws, each assigned to the population whose histogram is nearer (L1), with each encoding.
  // Soft at sigma = 1 (the library's default width, in the lattice's units) is right more often.
  Eigen::MatrixXd C(49, 2);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) C.row(7 * i + j) << i - 3.0, j - 3.0;
  const auto cb = kmeans_codebook::from_centroids(C);
  std::mt19937 rng(11);
  const auto draw = [&](Eigen::Index n, double mx) {
    std::normal_distribution<double> gx(mx, 1.2), gy(0.2, 1.2);
    Eigen::MatrixXd X(n, 2);
    for (Eigen::Index i = 0; i < n; ++i) X.row(i) << gx(rng), gy(rng);
    return X;
  };
  const Eigen::MatrixXd P0 = draw(20000, -0.25), P1 = draw(20000, 0.25);
  const Eigen::VectorXd hard0 = hard_histogram(cb, P0), hard1 = hard_histogram(cb, P1);
  const Eigen::VectorXd soft0 = soft_histogram(cb, P0, 1.0), soft1 = soft_histogram(cb, P1, 1.0);
  int hard_right = 0, soft_right = 0;
  for (int k = 0; k < 1000; ++k) {
    const int truth = k % 2;
    const Eigen::MatrixXd X = draw(8, truth ? 0.25 : -0.25);
    const Eigen::VectorXd h = hard_histogram(cb, X), s = soft_histogram(cb, X, 1.0);
    hard_right += ((h - hard1).lpNorm<1>() < (h - hard0).lpNorm<1>()) == (truth == 1);
    soft_right += ((s - soft1).lpNorm<1>() < (s - soft0).lpNorm<1>()) == (truth == 1);
  }
  INFO("right of 1000: hard " << hard_right << ", soft " << soft_right);
  CHECK(soft_right > hard_right + 20);  // seeds 11-14: +52, +71, +45, +35
}

TEST_CASE("assignment names round-trip and an unknown name is refused naming it", "[bow]") {
  for (const assignment a : {assignment::hard, assignment::soft}) CHECK(assignment_from_string(to_string(a)) == a);
  CHECK(std::string(to_string(assignment::soft)) == "soft");
  CHECK_THROWS_WITH(assignment_from_string("fuzzy"), Catch::Matchers::Contains("unknown encoding 'fuzzy'"));
}
