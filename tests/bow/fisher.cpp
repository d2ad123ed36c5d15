#include "kintraj/bow/fisher.hpp"

#include <numbers>
#include <random>

#include <catch2/catch.hpp>

using namespace kintraj::bow;

namespace {

// Rows drawn from the mixture (w, mu, var), seeded.
Eigen::MatrixXd draw(const Eigen::VectorXd& w, const Eigen::MatrixXd& mu, const Eigen::MatrixXd& var, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::discrete_distribution<int> pick(w.data(), w.data() + w.size());
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd X(n, mu.cols());
  for (int i = 0; i < n; ++i) {
    const int j = pick(rng);
    for (Eigen::Index d = 0; d < mu.cols(); ++d) X(i, d) = mu(j, d) + std::sqrt(var(j, d)) * g(rng);
  }
  return X;
}

struct three_gaussians {
  Eigen::VectorXd w{{0.5, 0.3, 0.2}};
  Eigen::MatrixXd mu{{-6, 0, 1}, {0, 6, -1}, {6, 0, 0}};
  Eigen::MatrixXd var{{1, 0.5, 2}, {0.7, 1, 1}, {1.5, 0.8, 0.6}};
  gaussian_mixture g = gaussian_mixture::from_parameters(w, mu, var);
};

}  // namespace

TEST_CASE("gaussian_mixture posteriors sum to one and follow Bayes' rule", "[bow]") {
  const three_gaussians m;
  const Eigen::MatrixXd X = draw(m.w, m.mu, m.var, 50, 1);
  const Eigen::MatrixXd P = m.g.posteriors(X);
  REQUIRE(P.rows() == 50);
  REQUIRE(P.cols() == 3);
  CHECK((P.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-12);
  // Known answer at one point, from the densities written out.
  const Eigen::RowVectorXd x{{-1.0, 2.0, 0.5}};
  Eigen::Vector3d p;
  for (int j = 0; j < 3; ++j) {
    double q = m.w(j);
    for (int d = 0; d < 3; ++d) q *= std::exp(-0.5 * std::pow(x(d) - m.mu(j, d), 2) / m.var(j, d)) / std::sqrt(2 * std::numbers::pi * m.var(j, d));
    p(j) = q;
  }
  p /= p.sum();
  const Eigen::MatrixXd px = m.g.posteriors(Eigen::MatrixXd(x));
  for (int j = 0; j < 3; ++j) CHECK(px(0, j) == Approx(p(j)).epsilon(1e-9));
}

TEST_CASE("gaussian_mixture fit finds well-separated Gaussians, deterministically", "[bow]") {
  const three_gaussians m;
  const Eigen::MatrixXd X = draw(m.w, m.mu, m.var, 3000, 2);
  gmm_params p;
  p.k = 3;
  gaussian_mixture a(p), b(p);
  a.fit(X);
  b.fit(X);
  // EM's law: the log-likelihood never falls from one iteration to the next.
  const auto& ll = a.log_likelihood_history();
  REQUIRE(ll.size() >= 2);
  for (std::size_t i = 1; i < ll.size(); ++i) CHECK(ll[i] >= ll[i - 1] - 1e-9);
  REQUIRE(a.size() == 3);
  CHECK(a.weights().sum() == Approx(1));
  CHECK((a.weights().array() > 0).all());
  CHECK((a.variances().array() >= p.min_variance).all());
  CHECK(a.means() == b.means());
  CHECK(a.variances() == b.variances());
  // Each true Gaussian is matched by a fitted one: mean within 0.2, variances within 25 %,
  // weight within 0.05 (3000 draws).
  for (int j = 0; j < 3; ++j) {
    Eigen::Index best = 0;
    (a.means().rowwise() - m.mu.row(j)).rowwise().norm().minCoeff(&best);
    CAPTURE(j);
    CHECK((a.means().row(best) - m.mu.row(j)).norm() < 0.2);
    CHECK((a.variances().row(best).array() / m.var.row(j).array() - 1).abs().maxCoeff() < 0.25);
    CHECK(std::abs(a.weights()(best) - m.w(j)) < 0.05);
  }
}

TEST_CASE("gaussian_mixture fit on fewer rows than Gaussians, and bad input", "[bow]") {
  Eigen::MatrixXd X{{0, 0}, {1, 0}, {0, 1}};
  gmm_params p;
  p.k = 16;
  gaussian_mixture g(p);
  g.fit(X);
  CHECK(g.size() == 3);
  CHECK(g.weights().sum() == Approx(1));
  CHECK((g.variances().array() >= p.min_variance).all());
  Eigen::MatrixXd bad = X;
  bad(1, 1) = std::nan("");
  CHECK_THROWS_AS(g.fit(bad), kintraj::invalid_argument);
  CHECK_THROWS_AS(g.fit(Eigen::MatrixXd(0, 2)), kintraj::invalid_argument);
  CHECK_THROWS_AS(g.posteriors(Eigen::MatrixXd::Zero(2, 3)), kintraj::invalid_argument);
  CHECK_THROWS_AS(gaussian_mixture().posteriors(X), kintraj::invalid_argument);
  gmm_params q;
  q.min_variance = 0;
  CHECK_THROWS_AS(gaussian_mixture(q), kintraj::invalid_argument);
  CHECK_THROWS_AS(gaussian_mixture::from_parameters(Eigen::VectorXd::Ones(2), Eigen::MatrixXd::Zero(2, 2), -Eigen::MatrixXd::Ones(2, 2)),
                  kintraj::invalid_argument);
}

TEST_CASE("fisher_gradients: the score of the model's own samples has mean zero", "[bow]") {
  // E[a_j] = E[u_j] = E[v_j] = 0 under the model (the expected score vanishes); a wrong
  // posterior or a wrong variance term (sigma for sigma^2) breaks it.  Shifted samples give a
  // mean gradient along the shift (u > 0 in every Gaussian and dimension); samples of the first
  // Gaussian alone give it more than its weight (a_0 > 0) and the others less.
  const three_gaussians m;
  const Eigen::MatrixXd X = draw(m.w, m.mu, m.var, 60000, 3);
  const fisher_score f = fisher_gradients(m.g, X);
  REQUIRE(f.weights.size() == 3);
  REQUIRE(f.means.rows() == 3);
  CHECK(f.weights.cwiseAbs().maxCoeff() < 0.02);
  CHECK(f.means.cwiseAbs().maxCoeff() < 0.02);
  CHECK(f.variances.cwiseAbs().maxCoeff() < 0.02);
  CHECK((fisher_gradients(m.g, X.array() + 0.5).means.array() > 0.1).all());
  const Eigen::MatrixXd first = draw(Eigen::VectorXd::Ones(1), m.mu.topRows(1), m.var.topRows(1), 500, 5);
  const fisher_score a = fisher_gradients(m.g, first);
  // All in Gaussian 0: a_0 = (1 - w_0) / sqrt(w_0), a_j = -w_j / sqrt(w_j) = -sqrt(w_j).
  CHECK(a.weights(0) == Approx((1 - m.w(0)) / std::sqrt(m.w(0))).margin(1e-6));
  CHECK(a.weights(1) == Approx(-std::sqrt(m.w(1))).margin(1e-6));
  CHECK(a.weights(2) == Approx(-std::sqrt(m.w(2))).margin(1e-6));
}

TEST_CASE("fisher_gradients known answer: one Gaussian in one dimension", "[bow]") {
  const auto g = gaussian_mixture::from_parameters(Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Constant(1, 1, 2.0),
                                                   Eigen::MatrixXd::Constant(1, 1, 4.0));
  const Eigen::MatrixXd X{{1.0}, {3.0}, {4.0}};
  // e = (x - 2) / 2 = -0.5, 0.5, 1: a = 0 (one Gaussian holds everything), u = mean e = 1/3,
  // v = mean(e^2 - 1) / sqrt 2 = -0.5 / sqrt 2.
  const fisher_score F = fisher_gradients(g, X);
  CHECK(F.weights(0) == Approx(0).margin(1e-12));
  CHECK(F.means(0, 0) == Approx(1.0 / 3));
  CHECK(F.variances(0, 0) == Approx(-0.5 / std::sqrt(2.0)));
  const double u = F.means(0, 0), v = F.variances(0, 0);
  const Eigen::VectorXd f = fisher_vector(g, X, 1.0);
  REQUIRE(f.size() == 3);
  CHECK(f(0) == Approx(0).margin(1e-12));
  CHECK(f(1) == Approx(u / std::hypot(u, v)));
  CHECK(f(2) == Approx(v / std::hypot(u, v)));
  // alpha 0.5: sign-square-root before the L2 norm.
  const Eigen::VectorXd h = fisher_vector(g, X);
  const double a = std::sqrt(1.0 / 3), b = -std::sqrt(0.5 / std::sqrt(2.0));
  CHECK(h(1) == Approx(a / std::hypot(a, b)));
  CHECK(h(2) == Approx(b / std::hypot(a, b)));
}

TEST_CASE("fisher_vector is unit-norm, independent of the descriptors' order, zero without descriptors", "[bow]") {
  const three_gaussians m;
  const Eigen::MatrixXd X = draw(m.w, m.mu, m.var, 40, 4);
  const Eigen::VectorXd f = fisher_vector(m.g, X);
  REQUIRE(f.size() == 3 * (2 * 3 + 1));
  CHECK(f.norm() == Approx(1));
  const Eigen::MatrixXd R = X.colwise().reverse();
  CHECK((fisher_vector(m.g, R) - f).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(fisher_vector(m.g, Eigen::MatrixXd(0, 3)).isZero());
  CHECK(fisher_vector(m.g, Eigen::MatrixXd(0, 3)).size() == 21);
  CHECK_THROWS_AS(fisher_vector(m.g, X, 0.0), kintraj::invalid_argument);
}
