#include "kintraj/bow/kmeans.hpp"

#include <random>

#include <catch2/catch.hpp>

using kintraj::bow::kmeans_codebook;
using kintraj::bow::kmeans_params;

namespace {
/// n points around each of the given centres, isotropic Gaussian of sigma.
Eigen::MatrixXd blobs(const Eigen::MatrixXd& centres, int n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  Eigen::MatrixXd X(centres.rows() * n, centres.cols());
  for (Eigen::Index c = 0; c < centres.rows(); ++c)
    for (int i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < centres.cols(); ++j) X(c * n + i, j) = centres(c, j) + g(rng);
  return X;
}
Eigen::MatrixXd random_centres(int k, int d, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  Eigen::MatrixXd C(k, d);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < d; ++j) C(i, j) = u(rng);
  return C;
}
}  // namespace

TEST_CASE("k-means recovers well separated Gaussian blobs", "[bow]") {
  Eigen::MatrixXd centres(5, 3);
  centres << 0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, 10, 10, 10, 10;
  const auto X = blobs(centres, 200, 0.5, 3);
  kmeans_codebook cb(kmeans_params{5, 3, 100, 100000, 1e-9, 7});
  cb.fit(X);
  REQUIRE(cb.size() == 5);
  for (Eigen::Index c = 0; c < 5; ++c) {
    Eigen::Index j;
    (cb.centroids().rowwise() - centres.row(c)).rowwise().squaredNorm().minCoeff(&j);
    CHECK((cb.centroids().row(j) - centres.row(c)).norm() < 0.15);  // 0.5 / sqrt(200) * 3 sigma-ish
  }
  const auto labels = cb.encode_all(X);
  for (int c = 0; c < 5; ++c)
    for (int i = 1; i < 200; ++i) CHECK(labels[c * 200 + i] == labels[c * 200]);
}

TEST_CASE("encoding a word centre returns its index", "[bow]") {
  const auto X = blobs(random_centres(20, 8, 5, 1), 30, 1.0, 2);
  kmeans_codebook cb(kmeans_params{20, 1, 50, 100000, 1e-6, 3});
  cb.fit(X);
  for (int i = 0; i < cb.size(); ++i) CHECK(cb.encode(cb.centroids().row(i)) == i);
  const auto D = cb.squared_distances(X.topRows(50));
  for (Eigen::Index i = 0; i < 50; ++i)
    CHECK(D(i, cb.encode(X.row(i))) == Approx((cb.centroids().row(cb.encode(X.row(i))) - X.row(i)).squaredNorm()).margin(1e-9));
}

TEST_CASE("a seeded fit is deterministic and the seed matters", "[bow]") {
  const auto X = blobs(random_centres(30, 8, 3, 5), 40, 1.5, 6);
  kmeans_params p{25, 2, 30, 500, 1e-6, 42};
  kmeans_codebook a(p), b(p);
  a.fit(X);
  b.fit(X);
  CHECK(a.centroids() == b.centroids());
  p.seed = 43;
  kmeans_codebook c(p);
  c.fit(X);
  CHECK(a.centroids() != c.centroids());
}

TEST_CASE("the k-means objective does not increase across iterations", "[bow]") {
  const auto X = blobs(random_centres(40, 8, 2, 8), 50, 1.5, 9);
  kmeans_codebook cb(kmeans_params{40, 1, 100, 100000, 0.0, 11});
  cb.fit(X);
  const auto& h = cb.objective_history();
  REQUIRE(h.size() >= 3);
  for (std::size_t i = 1; i < h.size(); ++i) CHECK(h[i] <= h[i - 1] * (1 + 1e-12));
  CHECK(h.back() < h.front());
}

TEST_CASE("k-means clamps k to the sample count and rejects bad input", "[bow]") {
  Eigen::MatrixXd X(3, 2);
  X << 0, 0, 1, 1, 2, 2;
  kmeans_codebook cb(kmeans_params{10});
  cb.fit(X);
  CHECK(cb.size() == 3);
  CHECK_THROWS_AS(cb.fit(Eigen::MatrixXd(0, 2)), kintraj::invalid_argument);
  X(0, 0) = std::nan("");
  CHECK_THROWS_AS(cb.fit(X), kintraj::invalid_argument);
  CHECK_THROWS_AS(kmeans_codebook{}.encode(Eigen::RowVectorXd::Zero(2)), kintraj::invalid_argument);
}

TEST_CASE("invalid k-means parameters are refused by name, not clamped", "[bow]") {
  using Catch::Contains;
  CHECK_NOTHROW(kmeans_params{}.validate());
  auto with = [](auto set) {
    kmeans_params p;
    set(p);
    return p;
  };
  CHECK_THROWS_WITH(kmeans_codebook(with([](auto& p) { p.k = 0; })), Contains("k must be >= 1"));
  CHECK_THROWS_WITH(kmeans_codebook(with([](auto& p) { p.restarts = 0; })), Contains("restarts"));
  CHECK_THROWS_WITH(kmeans_codebook(with([](auto& p) { p.max_iterations = -1; })), Contains("max_iterations"));
  CHECK_THROWS_WITH(kmeans_codebook(with([](auto& p) { p.max_samples = 0; })), Contains("max_samples"));
  CHECK_THROWS_WITH(kmeans_codebook(with([](auto& p) { p.tolerance = std::nan(""); })), Contains("tolerance"));
  CHECK_THROWS_AS(kmeans_codebook(with([](auto& p) { p.tolerance = -1; })), kintraj::invalid_argument);
}

TEST_CASE("the fit sample is capped at max_samples", "[bow]") {
  const auto X = blobs(random_centres(4, 2, 5, 1), 1000, 0.3, 2);
  kmeans_codebook a(kmeans_params{4, 1, 50, 200, 1e-6, 5});
  a.fit(X);
  // with a 200-row sample the centres are still close to the 4000-row fit
  kmeans_codebook b(kmeans_params{4, 1, 50, 100000, 1e-6, 5});
  b.fit(X);
  for (Eigen::Index i = 0; i < 4; ++i)
    CHECK((b.centroids().rowwise() - a.centroids().row(i)).rowwise().norm().minCoeff() < 0.2);
}
