#include "kintraj/bow/standardiser.hpp"

#include <random>

#include <catch2/catch.hpp>

using kintraj::bow::standardiser;

TEST_CASE("standardised training descriptors have zero mean and unit deviation", "[bow]") {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd X(500, 4);
  for (Eigen::Index i = 0; i < X.rows(); ++i) X.row(i) << 3 + 2 * g(rng), -1 + 0.01 * g(rng), 7.0, g(rng) * 100;
  standardiser s;
  s.fit(X);
  const Eigen::MatrixXd Z = s.transform(X);
  CHECK(Z.colwise().mean().cwiseAbs().maxCoeff() < 1e-10);
  for (int j : {0, 1, 3}) CHECK(std::sqrt(Z.col(j).squaredNorm() / 500) == Approx(1));
  CHECK(s.scale()(2) == 1);  // constant column: scale 1, not a division by zero
  const standardiser r(s.mean(), s.scale());
  CHECK(r.transform(X) == Z);
  CHECK_THROWS_AS(s.transform(Eigen::MatrixXd(2, 3)), kintraj::invalid_argument);
  CHECK_THROWS_AS(standardiser(Eigen::RowVectorXd::Zero(2), Eigen::RowVectorXd::Zero(2)), kintraj::invalid_argument);
}
