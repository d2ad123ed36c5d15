#ifndef KINTRAJ_BOW_FISHER_HPP
#define KINTRAJ_BOW_FISHER_HPP

/// \file
/// Fisher-vector encoding (Perronnin, Sanchez and Mensink, "Improving the Fisher kernel for
/// large-scale image classification", ECCV 2010; the encoding Wang and Schmid, ICCV 2013, use
/// for dense trajectories): a diagonal Gaussian mixture over the descriptors
/// (`gaussian_mixture`, fitted by EM from a seeded k-means start) and, per video, the
/// gradient of the descriptors' mean log-likelihood with respect to the Gaussians' weights,
/// means and variances (`fisher_gradients`), power- and L2-normalised (`fisher_vector`).  Where a
/// histogram counts which word a descriptor is near, the Fisher vector also keeps where it
/// lies relative to that word, so few Gaussians (16 by default, against 250 words) describe a
/// video and a few descriptors (a far or small person's tracks) fill all of its entries: the
/// reason it was tried for sparse videos.  On the synthetic gestures it gained nothing over
/// the soft histogram (docs/results.md), so it is an option (`--encoding fisher`).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kintraj/bow/kmeans.hpp"
#include "kintraj/core/error.hpp"

namespace kintraj::bow {

/// Parameters of `gaussian_mixture`.
struct gmm_params {
  int k = 16;                         ///< Gaussians (a fit on fewer descriptors gets one per descriptor)
  int max_iterations = 100;           ///< EM iterations
  double tolerance = 1e-6;            ///< EM stops when the log-likelihood gains less than this (relative)
  double min_variance = 1e-3;         ///< variance floor per dimension (the descriptors are standardised:
                                      ///< a Gaussian on a few equal descriptors cannot collapse)
  Eigen::Index max_samples = 100000;  ///< fit on a seeded random sample of at most this many rows
  std::uint64_t seed = 1;             ///< seeds the sample and the k-means start

  /// Throws `invalid_argument` naming the field unless k, max_iterations and max_samples are
  /// >= 1, tolerance is finite and >= 0 and min_variance finite and > 0.
  void validate() const {
    auto need = [](bool ok, const char* what) {
      if (!ok) throw invalid_argument(std::string("gmm_params: ") + what);
    };
    need(k >= 1, "k must be >= 1");
    need(max_iterations >= 1, "max_iterations must be >= 1");
    need(max_samples >= 1, "max_samples must be >= 1");
    need(std::isfinite(tolerance) && tolerance >= 0, "tolerance must be finite and >= 0");
    need(std::isfinite(min_variance) && min_variance > 0, "min_variance must be finite and > 0");
  }
};

/// A mixture of `size()` Gaussians with diagonal covariances over descriptors of
/// `dimension()` entries.  Laws (tests/bow/fisher.cpp): the weights are positive and sum to
/// 1, every variance is >= min_variance; the posteriors of every row sum to 1; a seeded fit
/// is deterministic; a fit on well-separated clusters finds their means.
class gaussian_mixture {
 public:
  gaussian_mixture() = default;
  /// A mixture to fit with `p`; throws `invalid_argument` on invalid parameters.
  explicit gaussian_mixture(gmm_params p) : params_(p) { params_.validate(); }
  /// A mixture with given weights (k), means and variances (k x d), e.g. read from a model
  /// file; throws `invalid_argument` unless the sizes agree, the weights are positive and
  /// the variances finite and positive.
  static gaussian_mixture from_parameters(Eigen::VectorXd weights, Eigen::MatrixXd means, Eigen::MatrixXd variances, gmm_params p = {}) {
    if (weights.size() == 0 || means.rows() != weights.size() || variances.rows() != means.rows() || variances.cols() != means.cols())
      throw invalid_argument("gaussian_mixture: weights, means and variances differ in size");
    if (!(weights.array() > 0).all() || !means.allFinite() || !variances.allFinite() || !(variances.array() > 0).all())
      throw invalid_argument("gaussian_mixture: weights and variances must be positive, means finite");
    gaussian_mixture g;
    g.params_ = p;  // the parameters of an earlier fit, kept as read: no fit follows
    g.weights_ = weights / weights.sum();
    g.means_ = std::move(means);
    g.variances_ = std::move(variances);
    g.cache();
    return g;
  }

  /// Fits the mixture to the rows of X (at least one, finite values): a seeded sample of at
  /// most max_samples rows, k-means (one k-means++ run of `kmeans_codebook`) for the start,
  /// then EM (Dempster, Laird and Rubin 1977; diagonal covariances, the variances floored at
  /// min_variance) until the mean log-likelihood gains less than `tolerance` of itself;
  /// min(k, rows) Gaussians.  Written here on Eigen rather than with cv::ml::EM, which took
  /// 36 s for one fit of 35000 x 23 descriptors and 16 Gaussians (this one: docs/learning.md)
  /// and draws from OpenCV's global generator.
  void fit(const Eigen::MatrixXd& X) {
    require_training_rows(X, "gaussian_mixture::fit");
    std::mt19937_64 rng(params_.seed);
    const Eigen::MatrixXd S = seeded_sample(X, params_.max_samples, rng);
    kmeans_params kp;
    kp.k = std::min<int>(params_.k, static_cast<int>(S.rows()));
    kp.restarts = 1;
    kp.max_samples = S.rows();
    kp.seed = rng();
    kmeans_codebook start(kp);
    start.fit(S);
    const int k = start.size();
    // The start: every Gaussian its word's share, mean and within-word variance.
    const auto words = start.encode_all(S);
    Eigen::VectorXd count = Eigen::VectorXd::Zero(k);
    Eigen::MatrixXd squares = Eigen::MatrixXd::Zero(k, S.cols());
    for (Eigen::Index i = 0; i < S.rows(); ++i) {
      const int j = words[static_cast<std::size_t>(i)];
      count(j) += 1;
      squares.row(j) += (S.row(i) - start.centroids().row(j)).array().square().matrix();
    }
    means_ = start.centroids();
    weights_ = count.cwiseMax(1.0);
    weights_ /= weights_.sum();
    log_likelihood_.clear();
    if (k == 1 || S.rows() < 2 * k) {
      // Too few rows for EM to estimate k variances: the pooled within-word variance for
      // every Gaussian (k-means' own answer as a mixture).
      variances_ = (squares.colwise().sum() / static_cast<double>(S.rows())).replicate(k, 1).cwiseMax(params_.min_variance);
      cache();
      return;
    }
    variances_ = (squares.array().colwise() / count.cwiseMax(1.0).array()).matrix().cwiseMax(params_.min_variance);
    cache();
    const Eigen::MatrixXd S2 = S.array().square().matrix();
    double previous = -std::numeric_limits<double>::infinity();
    for (int it = 0; it < params_.max_iterations; ++it) {
      double ll = 0;
      const Eigen::MatrixXd G = responsibilities(S, &ll);  // E step
      log_likelihood_.push_back(ll);
      // M step (the maximum-likelihood update; a Gaussian whose responsibility vanished keeps
      // its parameters and a tiny weight rather than dividing by zero).
      const Eigen::VectorXd n = G.colwise().sum().transpose();
      const Eigen::MatrixXd sx = G.transpose() * S, sxx = G.transpose() * S2;
      for (int j = 0; j < k; ++j) {
        if (!(n(j) > 1e-9)) continue;
        means_.row(j) = sx.row(j) / n(j);
        variances_.row(j) = (sxx.row(j) / n(j) - means_.row(j).cwiseAbs2()).cwiseMax(params_.min_variance);
      }
      weights_ = (n / static_cast<double>(S.rows())).cwiseMax(1e-12);
      weights_ /= weights_.sum();
      cache();
      if (std::abs(ll - previous) <= params_.tolerance * std::abs(ll)) break;
      previous = ll;
    }
    if (!means_.allFinite() || !variances_.allFinite()) throw error("gaussian_mixture::fit: EM gave non-finite parameters");
  }

  /// The mean log-likelihood per descriptor of the training sample before each EM iteration
  /// of the last fit (non-decreasing, EM's law; empty for the few-rows fallback).
  const std::vector<double>& log_likelihood_history() const noexcept { return log_likelihood_; }

  int size() const noexcept { return static_cast<int>(means_.rows()); }
  int dimension() const noexcept { return static_cast<int>(means_.cols()); }
  const Eigen::VectorXd& weights() const noexcept { return weights_; }
  const Eigen::MatrixXd& means() const noexcept { return means_; }
  const Eigen::MatrixXd& variances() const noexcept { return variances_; }
  const gmm_params& params() const noexcept { return params_; }

  /// The posteriors gamma_ij = w_j N(x_i; mu_j, Sigma_j) / sum_l w_l N(x_i; mu_l, Sigma_l)
  /// (rows of X x Gaussians; each row sums to 1, computed in log space).
  Eigen::MatrixXd posteriors(const Eigen::MatrixXd& X) const {
    check(X);
    return responsibilities(X, nullptr);
  }

 private:
  void check(const Eigen::MatrixXd& X) const {
    if (means_.rows() == 0) throw invalid_argument("gaussian_mixture: not fitted");
    if (X.cols() != means_.cols())
      throw invalid_argument("gaussian_mixture: descriptors have " + std::to_string(X.cols()) + " entries, the mixture " +
                             std::to_string(means_.cols()));
  }
  // The posteriors of the rows of X; with `mean_ll`, also the mean log-likelihood of the rows.
  Eigen::MatrixXd responsibilities(const Eigen::MatrixXd& X, double* mean_ll) const {
    // log w_j N(x; mu_j, Sigma_j) = -1/2 sum_d (x_d - mu_jd)^2 / var_jd + log_norm_j - d/2 log(2 pi)
    Eigen::MatrixXd L = -0.5 * (X.array().square().matrix() * inv_var_.transpose()) + X * mean_over_var_.transpose();
    L.rowwise() += log_norm_.transpose();
    double total = 0;
    for (Eigen::Index i = 0; i < L.rows(); ++i) {
      const double m = L.row(i).maxCoeff();
      L.row(i) = (L.row(i).array() - m).exp();
      const double z = L.row(i).sum();
      L.row(i) /= z;
      total += m + std::log(z);
    }
    if (mean_ll)
      *mean_ll = total / static_cast<double>(std::max<Eigen::Index>(L.rows(), 1)) - 0.5 * static_cast<double>(X.cols()) * std::log(2 * std::numbers::pi);
    return L;
  }

  void cache() {
    inv_var_ = variances_.cwiseInverse();
    mean_over_var_ = means_.cwiseProduct(inv_var_);
    // log w_j - 1/2 sum_d log var_jd - 1/2 sum_d mu_jd^2 / var_jd
    log_norm_ = weights_.array().log().matrix() - 0.5 * variances_.array().log().rowwise().sum().matrix() -
                0.5 * means_.cwiseProduct(mean_over_var_).rowwise().sum();
  }

  gmm_params params_{};
  Eigen::VectorXd weights_;
  Eigen::MatrixXd means_, variances_;
  Eigen::MatrixXd inv_var_, mean_over_var_;
  Eigen::VectorXd log_norm_;
  std::vector<double> log_likelihood_;
};

/// The normalised gradients of the mean log-likelihood of n descriptors under a mixture
/// (`fisher_gradients`), one block per parameter kind.
struct fisher_score {
  Eigen::VectorXd weights;    ///< k: with respect to the (soft-max) weights
  Eigen::MatrixXd means;      ///< k x d: with respect to the means
  Eigen::MatrixXd variances;  ///< k x d: with respect to the standard deviations
};

/// The gradients of the mean log-likelihood of the rows x_i of X (n >= 1) under `g`,
/// normalised by the Fisher information's diagonal (Perronnin, Sanchez and Mensink 2010,
/// eqs. 16-17; the weights' term as Sanchez et al., IJCV 2013, eq. 31): with gamma_ij the
/// posteriors and e_ij = (x_i - mu_j) / sigma_j (per dimension),
///   a_j = sum_i (gamma_ij - w_j) / (n sqrt(w_j)),
///   u_j = sum_i gamma_ij e_ij / (n sqrt(w_j)),   v_j = sum_i gamma_ij (e_ij^2 - 1) / (n sqrt(2 w_j)).
/// a says how much more (or less) of the descriptors each Gaussian holds than its weight,
/// which is what a word histogram says; u and v where in the Gaussian they lie.  For
/// descriptors drawn from `g` itself all three have mean zero (the expected score vanishes).
inline fisher_score fisher_gradients(const gaussian_mixture& g, const Eigen::MatrixXd& X) {
  if (X.rows() == 0) throw invalid_argument("fisher_gradients: no descriptors");
  const Eigen::MatrixXd G = g.posteriors(X);  // n x k
  const int k = g.size();
  const auto n = static_cast<double>(X.rows());
  fisher_score f{Eigen::VectorXd(k), Eigen::MatrixXd(k, g.dimension()), Eigen::MatrixXd(k, g.dimension())};
  for (int j = 0; j < k; ++j) {
    const double w = g.weights()(j);
    const Eigen::RowVectorXd sd = g.variances().row(j).cwiseSqrt();
    const Eigen::MatrixXd E = (X.rowwise() - g.means().row(j)).array().rowwise() / sd.array();
    const Eigen::VectorXd gj = G.col(j);
    f.weights(j) = (gj.sum() - n * w) / (n * std::sqrt(w));
    f.means.row(j) = (gj.transpose() * E) / (n * std::sqrt(w));
    f.variances.row(j) = (gj.transpose() * (E.array().square() - 1.0).matrix()) / (n * std::sqrt(2.0 * w));
  }
  return f;
}

/// Entries of a Fisher vector under `g`: k (2 d + 1).
inline Eigen::Index fisher_vector_size(const gaussian_mixture& g) noexcept {
  return static_cast<Eigen::Index>(g.size()) * (2 * static_cast<Eigen::Index>(g.dimension()) + 1);
}

/// The improved Fisher vector of the rows of X: `fisher_gradients` flattened (a_1..a_k, then
/// u_1, ..., u_k, then v_1, ..., v_k, row by row: k (2 d + 1) numbers), then the power
/// normalisation sign(f) |f|^alpha (alpha 0.5: Perronnin et al.'s; 1: none) and the L2
/// normalisation, so ||f|| = 1.  No rows: the zero vector (a video without usable
/// trajectories), as the histograms' zero.
inline Eigen::VectorXd fisher_vector(const gaussian_mixture& g, const Eigen::MatrixXd& X, double alpha = 0.5) {
  if (!(alpha > 0 && alpha <= 1)) throw invalid_argument("fisher_vector: alpha must be in (0, 1]");
  Eigen::VectorXd f = Eigen::VectorXd::Zero(fisher_vector_size(g));
  if (X.rows() == 0) return f;
  const fisher_score s = fisher_gradients(g, X);
  Eigen::Index at = 0;
  f.head(s.weights.size()) = s.weights;
  at += s.weights.size();
  for (const Eigen::MatrixXd* m : {&s.means, &s.variances})
    for (Eigen::Index r = 0; r < m->rows(); ++r, at += m->cols()) f.segment(at, m->cols()) = m->row(r).transpose();
  f = f.unaryExpr([alpha](double v) { return std::copysign(std::pow(std::abs(v), alpha), v); });
  const double norm = f.norm();
  return norm > 0 ? Eigen::VectorXd(f / norm) : f;
}

}  // namespace kintraj::bow

#endif  // KINTRAJ_BOW_FISHER_HPP
