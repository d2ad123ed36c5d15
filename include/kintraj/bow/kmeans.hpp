#ifndef KINTRAJ_BOW_KMEANS_HPP
#define KINTRAJ_BOW_KMEANS_HPP

/// \file
/// `kmeans_codebook`: Lloyd's k-means on Eigen with k-means++ seeding (Arthur &
/// Vassilvitskii 2007), restarts, and a seeded subsample of the training
/// descriptors; nearest-word assignment by ||x||^2 - 2 x.c + ||c||^2 in blocks.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kintraj/bow/concepts.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/detail/openmp.hpp"

namespace kintraj::bow {

/// Parameters of `kmeans_codebook`.
struct kmeans_params {
  int k = 250;                        ///< words (a fit on fewer descriptors gets one word per descriptor)
  int restarts = 3;                   ///< independent k-means++ runs; the lowest objective wins
  int max_iterations = 100;           ///< Lloyd iterations per run
  Eigen::Index max_samples = 100000;  ///< fit on a seeded random sample of at most this many rows
  double tolerance = 1e-4;            ///< stop when the objective falls by less than this fraction
  std::uint64_t seed = 1;             ///< seeds sampling, seeding and restarts

  /// Throws `invalid_argument` naming the field unless k, restarts, max_iterations and
  /// max_samples are >= 1 and tolerance is finite and >= 0 (as solver_parameters::validate).
  void validate() const {
    auto need = [](bool ok, const char* what) {
      if (!ok) throw invalid_argument(std::string("kmeans_params: ") + what);
    };
    need(k >= 1, "k must be >= 1");
    need(restarts >= 1, "restarts must be >= 1");
    need(max_iterations >= 1, "max_iterations must be >= 1");
    need(max_samples >= 1, "max_samples must be >= 1");
    need(std::isfinite(tolerance) && tolerance >= 0, "tolerance must be finite and >= 0");
  }
};

/// At most `max_rows` rows of X drawn without replacement by `rng` (a partial Fisher-Yates
/// shuffle, in the order drawn); X itself when it has no more rows.
inline Eigen::MatrixXd seeded_sample(const Eigen::MatrixXd& X, Eigen::Index max_rows, std::mt19937_64& rng) {
  if (X.rows() <= max_rows) return X;
  std::vector<Eigen::Index> idx(static_cast<std::size_t>(X.rows()));
  std::iota(idx.begin(), idx.end(), Eigen::Index(0));
  for (Eigen::Index i = 0; i < max_rows; ++i) {
    std::uniform_int_distribution<Eigen::Index> pick(i, X.rows() - 1);
    std::swap(idx[static_cast<std::size_t>(i)], idx[static_cast<std::size_t>(pick(rng))]);
  }
  Eigen::MatrixXd S(max_rows, X.cols());
  for (Eigen::Index i = 0; i < max_rows; ++i) S.row(i) = X.row(idx[static_cast<std::size_t>(i)]);
  return S;
}

/// Throws `invalid_argument` "WHO: no descriptors" or "... hold NaN or Inf" unless X has rows,
/// all finite: what a fit of the codebook or the mixture needs.
inline void require_training_rows(const Eigen::MatrixXd& X, const char* who) {
  if (X.rows() == 0) throw invalid_argument(std::string(who) + ": no descriptors");
  if (!X.allFinite()) throw invalid_argument(std::string(who) + ": descriptors hold NaN or Inf");
}

/// A k-means vocabulary.  Models `MetricCodebook`.
class kmeans_codebook {
 public:
  kmeans_codebook() = default;
  /// A codebook to fit with `p`; throws `invalid_argument` on invalid parameters.
  explicit kmeans_codebook(kmeans_params p) : params_(p) { params_.validate(); }
  /// A codebook with given words (rows), e.g. read from a model file.
  static kmeans_codebook from_centroids(Eigen::MatrixXd centroids, kmeans_params p = {}) {
    if (centroids.rows() == 0) throw invalid_argument("kmeans_codebook: no centroids");
    kmeans_codebook c;
    c.params_ = p;  // the parameters of an earlier fit, kept as read: no fit follows
    c.centroids_ = std::move(centroids);
    c.norms_ = c.centroids_.rowwise().squaredNorm();
    return c;
  }

  /// Learns the words from the rows of X (at least one row, finite values): min(k, rows of
  /// the sample) words, so `size() < params().k` tells a caller the data had too few rows.
  void fit(const Eigen::MatrixXd& X) {
    require_training_rows(X, "kmeans_codebook::fit");
    std::mt19937_64 rng(params_.seed);
    const Eigen::MatrixXd S = seeded_sample(X, params_.max_samples, rng);
    const int k = static_cast<int>(std::min<Eigen::Index>(params_.k, S.rows()));
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < params_.restarts; ++r) {
      std::vector<double> history;
      Eigen::MatrixXd C = lloyd(S, seed_plus_plus(S, k, rng), history);
      if (history.back() < best) {
        best = history.back();
        centroids_ = std::move(C);
        history_ = std::move(history);
      }
    }
    norms_ = centroids_.rowwise().squaredNorm();
  }

  int size() const noexcept { return static_cast<int>(centroids_.rows()); }
  int dimension() const noexcept { return static_cast<int>(centroids_.cols()); }
  const Eigen::MatrixXd& centroids() const noexcept { return centroids_; }
  const kmeans_params& params() const noexcept { return params_; }
  /// Mean squared distance of the training sample to its word after each Lloyd
  /// iteration of the winning run (non-increasing).
  const std::vector<double>& objective_history() const noexcept { return history_; }

  /// Squared distances (rows of X x words), by ||x||^2 - 2 x.c + ||c||^2, clamped at 0.
  Eigen::MatrixXd squared_distances(const Eigen::MatrixXd& X) const {
    check(X);
    Eigen::MatrixXd D = (-2.0 * X * centroids_.transpose()).rowwise() + norms_.transpose();
    D.colwise() += X.rowwise().squaredNorm();
    return D.cwiseMax(0.0);
  }
  /// The nearest word of x.
  int encode(const Eigen::RowVectorXd& x) const {
    const Eigen::MatrixXd X = x;
    return encode_all(X).front();
  }
  /// The nearest word of every row of X (blocks of 4096 rows, OpenMP-parallel).
  std::vector<int> encode_all(const Eigen::MatrixXd& X) const {
    check(X);
    std::vector<int> out(static_cast<std::size_t>(X.rows()));
    assign(X, centroids_, norms_, out, nullptr);
    return out;
  }

 private:
  void check(const Eigen::MatrixXd& X) const {
    if (centroids_.rows() == 0) throw invalid_argument("kmeans_codebook: not fitted");
    if (X.cols() != centroids_.cols()) throw invalid_argument("kmeans_codebook: descriptor dimension mismatch");
  }

  /// Nearest centroid per row; `dist` (optional) receives the squared distances.
  /// Rows go in blocks of 256 through one distance buffer per thread (256 x k doubles,
  /// allocated once per call: a fresh 4096 x k temporary per block cost more in page
  /// faults and zeroing than the product itself).
  static void assign(const Eigen::MatrixXd& X, const Eigen::MatrixXd& C, const Eigen::VectorXd& cn, std::vector<int>& label,
                     std::vector<double>* dist) {
    constexpr Eigen::Index block = 256;
    const Eigen::Index n = X.rows();
    const Eigen::Index nb = (n + block - 1) / block;
    KINTRAJ_OMP_PARALLEL_IF(nb > 1)
    {
      Eigen::MatrixXd D(std::min(block, n), C.rows());
      KINTRAJ_OMP_FOR
      for (Eigen::Index b = 0; b < nb; ++b) {
        const Eigen::Index r0 = b * block, m = std::min(block, n - r0);
        auto Db = D.topRows(m);
        Db.noalias() = (-2.0 * X.middleRows(r0, m)) * C.transpose();
        for (Eigen::Index i = 0; i < m; ++i) {
          Eigen::Index j;
          const double d = (Db.row(i) + cn.transpose()).minCoeff(&j) + X.row(r0 + i).squaredNorm();
          label[static_cast<std::size_t>(r0 + i)] = static_cast<int>(j);
          if (dist) (*dist)[static_cast<std::size_t>(r0 + i)] = std::max(0.0, d);
        }
      }
    }
  }

  /// k-means++: the first word uniformly, each next one with probability
  /// proportional to the squared distance to the nearest word so far.
  static Eigen::MatrixXd seed_plus_plus(const Eigen::MatrixXd& S, int k, std::mt19937_64& rng) {
    const Eigen::Index n = S.rows();
    Eigen::MatrixXd C(k, S.cols());
    std::uniform_int_distribution<Eigen::Index> first(0, n - 1);
    C.row(0) = S.row(first(rng));
    Eigen::VectorXd d2 = (S.rowwise() - C.row(0)).rowwise().squaredNorm();
    std::uniform_real_distribution<double> u(0, 1);
    for (int c = 1; c < k; ++c) {
      const double total = d2.sum();
      Eigen::Index pick = 0;
      if (total > 0) {
        double target = u(rng) * total, acc = 0;
        for (pick = 0; pick < n - 1; ++pick) {
          acc += d2(pick);
          if (acc >= target) break;
        }
      } else {
        pick = std::uniform_int_distribution<Eigen::Index>(0, n - 1)(rng);
      }
      C.row(c) = S.row(pick);
      d2 = d2.cwiseMin((S.rowwise() - C.row(c)).rowwise().squaredNorm());
    }
    return C;
  }

  /// Lloyd iterations from C; history gets the objective after each assignment.
  /// An emptied word is moved onto the sample farthest from its word (the
  /// objective still cannot increase).
  Eigen::MatrixXd lloyd(const Eigen::MatrixXd& S, Eigen::MatrixXd C, std::vector<double>& history) const {
    const Eigen::Index n = S.rows();
    const int k = static_cast<int>(C.rows());
    std::vector<int> label(static_cast<std::size_t>(n), -1), previous;
    std::vector<double> dist(static_cast<std::size_t>(n));
    for (int it = 0; it < params_.max_iterations; ++it) {
      previous = label;
      const Eigen::VectorXd cn = C.rowwise().squaredNorm();
      assign(S, C, cn, label, &dist);
      const double obj = std::accumulate(dist.begin(), dist.end(), 0.0) / static_cast<double>(n);
      const bool settled = label == previous;
      const bool slow = !history.empty() && history.back() - obj <= params_.tolerance * history.back();
      history.push_back(obj);
      if (settled || slow) break;
      Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, S.cols());
      std::vector<Eigen::Index> count(static_cast<std::size_t>(k), 0);
      for (Eigen::Index i = 0; i < n; ++i) {
        sum.row(label[static_cast<std::size_t>(i)]) += S.row(i);
        ++count[static_cast<std::size_t>(label[static_cast<std::size_t>(i)])];
      }
      for (int c = 0; c < k; ++c) {
        if (count[static_cast<std::size_t>(c)] > 0) {
          C.row(c) = sum.row(c) / static_cast<double>(count[static_cast<std::size_t>(c)]);
        } else {
          const auto far = std::max_element(dist.begin(), dist.end()) - dist.begin();
          C.row(c) = S.row(far);
          dist[static_cast<std::size_t>(far)] = 0;
        }
      }
    }
    return C;
  }

  kmeans_params params_{};
  Eigen::MatrixXd centroids_;
  Eigen::VectorXd norms_;
  std::vector<double> history_;
};
static_assert(MetricCodebook<kmeans_codebook>);

}  // namespace kintraj::bow

#endif  // KINTRAJ_BOW_KMEANS_HPP
