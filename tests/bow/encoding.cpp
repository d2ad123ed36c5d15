#include "kintraj/bow/encoding.hpp"

#include <random>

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
