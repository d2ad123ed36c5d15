#ifndef KINTRAJ_FLOW_DOMINANT_MOTION_HPP
#define KINTRAJ_FLOW_DOMINANT_MOTION_HPP

/// \file
/// The dominant rigid motion of a scene flow: the one rigid motion that most of the points
/// follow, fitted robustly (weighted Kabsch / Umeyama without scale; least-trimmed-squares
/// concentration steps, then Tukey-biweight reweighting on a MAD scale).  The scene-flow
/// solver's rigid prior regularises the flow relative to it (`solver_parameters::rigid_prior`,
/// docs/scene_flow.md, "Rigid prior").

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SVD>

#include "kintraj/core/error.hpp"
#include "kintraj/flow/rigid_flow.hpp"

namespace kintraj::flow {

/// How `fit_dominant_motion` reweights.
struct dominant_motion_parameters {
  int trimmed_steps = 3;       ///< concentration steps: refits on the half of the points with the smallest residuals (>= 0)
  int iterations = 4;          ///< then reweighted fits with Tukey's biweight (>= 0)
  double tukey_c = 4.685;      ///< biweight constant, in units of the robust scale (95 % efficiency)
  double min_scale_m = 1e-4;   ///< floor of the robust scale, metres (noise-free flows)
};

/// The result of a fit: the motion, the robust scale (1.4826 x median residual of the last
/// fit, metres) and how many points with confidence kept at least half their weight at the end.
struct dominant_motion_fit {
  rigid_motion motion{};
  double scale_m = 0;
  std::size_t inliers = 0;
};

/// The weighted least-squares rigid motion T = argmin sum_i w_i |R X_i + t - Y_i|^2 with R a
/// rotation (Kabsch 1976; Umeyama 1991 without scale): centroids, the weighted cross-covariance,
/// its SVD, a reflection corrected by the sign of det.  Throws `invalid_argument` when the sizes
/// differ or the weights sum to zero.
inline rigid_motion weighted_rigid_fit(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& Y,
                                       const std::vector<double>& w) {
  if (X.size() != Y.size() || X.size() != w.size())
    throw invalid_argument("weighted_rigid_fit: point and weight counts differ");
  double sw = 0;
  Eigen::Vector3d cx = Eigen::Vector3d::Zero(), cy = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < X.size(); ++i) {
    sw += w[i];
    cx += w[i] * X[i];
    cy += w[i] * Y[i];
  }
  if (!(sw > 0)) throw invalid_argument("weighted_rigid_fit: the weights sum to zero");
  cx /= sw;
  cy /= sw;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < X.size(); ++i) H += w[i] * (X[i] - cx) * (Y[i] - cy).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  rigid_motion T;
  T.R = svd.matrixV() * D * svd.matrixU().transpose();
  T.t = cy - T.R * cx;
  return T;
}

namespace detail {
/// The weighted median of `e` (weights `c` >= 0, not all zero): the smallest e_i at which the
/// weights of the values <= e_i reach half the total.  Weighted quickselect (std::nth_element on
/// the part that holds the answer), O(n) on average; `work` is scratch space.
inline double weighted_median(const std::vector<double>& e, const std::vector<double>& c,
                              std::vector<std::pair<double, double>>& work) {
  work.resize(e.size());
  double total = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    work[i] = {e[i], c[i]};
    total += c[i];
  }
  const double target = 0.5 * total;
  auto lo = work.begin(), hi = work.end();
  double below = 0;  // weight of the values already known to lie below [lo, hi)
  const auto by_value = [](const std::pair<double, double>& a, const std::pair<double, double>& b) { return a.first < b.first; };
  while (hi - lo > 1) {
    const auto mid = lo + (hi - lo) / 2;
    std::nth_element(lo, mid, hi, by_value);
    double left = 0;
    for (auto it = lo; it != mid; ++it) left += it->second;
    if (below + left >= target) {
      hi = mid;
    } else if (below + left + mid->second >= target) {
      return mid->first;
    } else {
      below += left + mid->second;
      lo = mid + 1;
    }
  }
  // One value left, or none when rounding left the target beyond the last value: that value.
  return lo < hi ? lo->first : std::prev(lo)->first;
}
}  // namespace detail

/// The dominant rigid motion mapping X_i to Y_i = X_i + v_i, each point counted with its
/// confidence c_i >= 0 (all 1 when `confidence` is empty; the scene-flow solver gives a pixel
/// its squared image gradient, so that regions without texture, whose flow only the
/// regulariser sets, do not vote).  An unweighted fit (or `start`, e.g. the fit of a previous
/// iterate, when given); then `p.trimmed_steps` concentration steps of least trimmed squares
/// (Rousseeuw & Van Driessen 2006: refit on the points with the smallest residuals
/// e_i = |T(X_i) - Y_i| that hold half of the confidence; each step cannot raise the trimmed
/// sum, and it escapes the pull of a large minority that plain reweighting from the
/// least-squares start does not); then `p.iterations` refits with weights
/// c_i (1 - (e_i / (k s))^2)^2 for e_i < k s, else 0 (Tukey's biweight: points far from the
/// motion do not pull it at all), s = max(1.4826 median(e), min_scale_m) with the
/// confidence-weighted median, for the efficiency of using every inlier.  So the motion followed
/// by most of the confidence wins over a minority moving otherwise (up to nearly half).
/// Throws `invalid_argument` with fewer than 3 points, different counts, negative or all-zero
/// confidence or bad parameters.
inline dominant_motion_fit fit_dominant_motion(const std::vector<Eigen::Vector3d>& X,
                                               const std::vector<Eigen::Vector3d>& Y,
                                               const dominant_motion_parameters& p = {},
                                               const rigid_motion* start = nullptr,
                                               const std::vector<double>& confidence = {}) {
  if (X.size() != Y.size()) throw invalid_argument("fit_dominant_motion: point counts differ");
  if (X.size() < 3) throw invalid_argument("fit_dominant_motion: needs at least 3 points");
  if (!confidence.empty() && confidence.size() != X.size())
    throw invalid_argument("fit_dominant_motion: confidence and point counts differ");
  if (p.trimmed_steps < 0 || p.iterations < 0 || !(p.tukey_c > 0) || !(p.min_scale_m > 0))
    throw invalid_argument(
        "fit_dominant_motion: trimmed_steps and iterations must be >= 0, tukey_c and min_scale_m > 0");
  std::vector<double> c = confidence.empty() ? std::vector<double>(X.size(), 1.0) : confidence;
  double total = 0;
  for (const double ci : c) {
    if (!(ci >= 0) || !std::isfinite(ci)) throw invalid_argument("fit_dominant_motion: a confidence is negative or not finite");
    total += ci;
  }
  if (!(total > 0)) throw invalid_argument("fit_dominant_motion: the confidences sum to zero");
  std::vector<double> w = c, e(X.size());
  std::vector<std::pair<double, double>> work;
  dominant_motion_fit fit;
  fit.motion = start ? *start : weighted_rigid_fit(X, Y, w);
  // Residuals of the current fit; returns their confidence-weighted median.
  auto residuals = [&] {
    for (std::size_t i = 0; i < X.size(); ++i) e[i] = (fit.motion(X[i]) - Y[i]).norm();
    return detail::weighted_median(e, c, work);
  };
  for (int it = 0; it < p.trimmed_steps; ++it) {
    const double med = residuals();
    for (std::size_t i = 0; i < X.size(); ++i) w[i] = e[i] <= med ? c[i] : 0.0;
    fit.motion = weighted_rigid_fit(X, Y, w);
  }
  for (int it = 0;; ++it) {
    fit.scale_m = std::max(1.4826 * residuals(), p.min_scale_m);
    const double cs = p.tukey_c * fit.scale_m;
    fit.inliers = 0;
    for (std::size_t i = 0; i < X.size(); ++i) {
      const double r = e[i] / cs;
      const double k = r < 1.0 ? (1.0 - r * r) * (1.0 - r * r) : 0.0;
      w[i] = c[i] * k;
      if (k >= 0.5 && c[i] > 0) ++fit.inliers;
    }
    if (it == p.iterations) break;
    fit.motion = weighted_rigid_fit(X, Y, w);
  }
  return fit;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_DOMINANT_MOTION_HPP
