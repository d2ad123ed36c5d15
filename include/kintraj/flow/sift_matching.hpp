#ifndef KINTRAJ_FLOW_SIFT_MATCHING_HPP
#define KINTRAJ_FLOW_SIFT_MATCHING_HPP

/// \file
/// SIFT matches between two RGB-D frames, lifted to 3-D displacements through both depths
/// (the sparse input of `sparse_matching`; Quiroga et al. 2014, Sec. 3.2).

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/detail/bilinear.hpp"
#include "kintraj/detail/openmp.hpp"

namespace kintraj::flow {

/// A feature seen at `x_t` in frame t and `x_t1` in frame t+1 (full-resolution pixels),
/// with the 3-D displacement delta = back_project(x_t1, Z_{t+1}) - back_project(x_t, Z_t) (metres).
struct match_3d {
  Eigen::Vector2f x_t = Eigen::Vector2f::Zero();
  Eigen::Vector2f x_t1 = Eigen::Vector2f::Zero();
  Eigen::Vector3f delta = Eigen::Vector3f::Zero();
};

/// How SIFT matches are found and filtered.
struct sift_match_options {
  int max_features = 1500;    ///< strongest SIFT keypoints kept per image (0 = all)
  float image_scale = 1.f;    ///< detect on the intensity resized by this factor, in (0, 1] (0.5: ~4x faster)
  int min_scaled_width = 160; ///< ...but only while the resized image stays at least this wide, pixels
  float ratio = 0.8f;         ///< Lowe's ratio test: best distance < ratio * second best
  bool mutual = true;         ///< keep a match only if it is also the best match backwards
  float max_motion_m = 0.5f;  ///< drop matches whose |delta| exceeds this (metres per frame)
  int consistency_neighbours = 8;      ///< k nearest matches (in frame t) compared with; 0 = no check
  float consistency_m = 0.03f;         ///< drop a match whose delta is this far from their median delta
};

/// Drops the matches whose 3-D displacement disagrees with the component-wise median of their
/// `k` nearest matches in frame t by more than `tol_m` (a local-rigidity vote against the
/// mismatches of repetitive texture).  Needs more than k matches; otherwise returns them all.
inline std::vector<match_3d> consistent_matches(const std::vector<match_3d>& m, int k, float tol_m) {
  if (k <= 0 || m.size() <= static_cast<std::size_t>(k)) return m;
  std::vector<match_3d> out;
  std::vector<std::pair<float, std::size_t>> d(m.size());
  std::array<std::vector<float>, 3> c;
  for (std::size_t i = 0; i < m.size(); ++i) {
    for (std::size_t j = 0; j < m.size(); ++j) d[j] = {(m[j].x_t - m[i].x_t).squaredNorm(), j};
    std::partial_sort(d.begin(), d.begin() + k + 1, d.end());
    for (auto& v : c) v.clear();
    for (int n = 1; n <= k; ++n)  // d[0] is the match itself
      for (int a = 0; a < 3; ++a) c[static_cast<std::size_t>(a)].push_back(m[d[static_cast<std::size_t>(n)].second].delta[a]);
    Eigen::Vector3f med;
    for (int a = 0; a < 3; ++a) {
      auto& v = c[static_cast<std::size_t>(a)];
      std::nth_element(v.begin(), v.begin() + k / 2, v.end());
      med[a] = v[static_cast<std::size_t>(k / 2)];
    }
    if ((m[i].delta - med).norm() <= tol_m) out.push_back(m[i]);
  }
  return out;
}

namespace detail {

/// Brute-force nearest neighbours between two sets of float descriptors (one per row), in
/// both directions from one L2 distance matrix (cv::batchDistance, the distances
/// cv::BFMatcher computes; this replaces its two knnMatch calls, a and b each way, by one
/// pass), on two OpenMP threads when there are two.  `ab[i]`: the nearest and second-nearest
/// row of `b` for row i of `a` (j, d1 <= d2; d2 = +inf when b has one row); `ba[j]`: the
/// nearest row of `a` for row j of `b` (-1 when a is empty).  Ties go to the lower index, as
/// in BFMatcher.
struct nearest_pairs {
  struct two_best {
    int j = -1;
    float d1 = std::numeric_limits<float>::infinity(), d2 = std::numeric_limits<float>::infinity();
  };
  std::vector<two_best> ab;
  std::vector<int> ba;
};

inline nearest_pairs nearest_descriptors(const cv::Mat& a, const cv::Mat& b) {
  nearest_pairs r;
  r.ab.resize(static_cast<std::size_t>(a.rows));
  r.ba.assign(static_cast<std::size_t>(b.rows), -1);
  if (a.rows == 0 || b.rows == 0) return r;
  const int na = a.rows, nb = b.rows;
  // D(i, j) = |a_i - b_j|: the two halves of a's rows on two threads (each row of D is
  // computed alone, so the split changes no value).
  cv::Mat D(na, nb, CV_32F);
  const auto rows = [&](int r0, int r1) {
    if (r1 <= r0) return;
    cv::Mat part = D.rowRange(r0, r1);
    cv::batchDistance(a.rowRange(r0, r1), b, part, CV_32F, cv::noArray(), cv::NORM_L2);
  };
  kintraj::detail::parallel_invoke([&] { rows(0, na / 2); }, [&] { rows(na / 2, na); });
  kintraj::detail::parallel_invoke(
      [&] {
        for (int i = 0; i < na; ++i) {
          const float* d = D.ptr<float>(i);
          auto& m = r.ab[static_cast<std::size_t>(i)];
          for (int j = 0; j < nb; ++j) {
            if (!(d[j] < m.d2)) continue;
            if (d[j] < m.d1) {
              m.d2 = m.d1;
              m.d1 = d[j];
              m.j = j;
            } else {
              m.d2 = d[j];
            }
          }
        }
      },
      [&] {
        std::vector<float> best(static_cast<std::size_t>(nb), std::numeric_limits<float>::infinity());
        for (int i = 0; i < na; ++i) {
          const float* d = D.ptr<float>(i);
          for (int j = 0; j < nb; ++j)
            if (d[j] < best[static_cast<std::size_t>(j)]) {
              best[static_cast<std::size_t>(j)] = d[j];
              r.ba[static_cast<std::size_t>(j)] = i;
            }
        }
      });
  return r;
}

}  // namespace detail

/// SIFT (cv::SIFT) keypoints of both intensity images, brute-force L2 matching with the
/// ratio test and the mutual check, lifted to 3-D with bilinear depth at both ends;
/// matches that touch a missing depth, or move more than `max_motion_m`, are dropped, and so
/// are those that fail `consistent_matches`.
inline std::vector<match_3d> sift_matches_3d(const rgbd_frame& t, const rgbd_frame& t1,
                                             const sift_match_options& o = {}) {
  const bool shrink = o.image_scale > 0.f && o.image_scale < 1.f &&
                      static_cast<float>(t.width()) * o.image_scale >= static_cast<float>(o.min_scaled_width);
  const float s = shrink ? o.image_scale : 1.f;
  // 8-bit (cv::SIFT's input), resized by s.
  auto to8 = [s](const image<float>& I) {
    cv::Mat m(I.height(), I.width(), CV_8U);
    for (int y = 0; y < I.height(); ++y) {
      const float* src = I.row(y);
      auto* dst = m.ptr<std::uint8_t>(y);
      for (int x = 0; x < I.width(); ++x) dst[x] = cv::saturate_cast<std::uint8_t>(src[x] * 255.f + 0.5f);
    }
    if (s < 1.f) cv::resize(m, m, cv::Size(), s, s, cv::INTER_AREA);
    return m;
  };
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  // The two frames' keypoints are independent: on two threads when there are two (cv::SIFT's
  // own parallel parts scale poorly on small images; running the two detections as jobs of
  // cv::parallel_for_ instead measured slower).  One detector per frame: no shared state.
  kintraj::detail::parallel_invoke(
      [&] { cv::SIFT::create(o.max_features)->detectAndCompute(to8(t.intensity), cv::noArray(), ka, da); },
      [&] { cv::SIFT::create(o.max_features)->detectAndCompute(to8(t1.intensity), cv::noArray(), kb, db); });
  std::vector<match_3d> out;
  if (ka.size() < 2 || kb.size() < 2) return out;
  const auto nn = detail::nearest_descriptors(da, db);
  const auto ca = t.camera.cast<float>();
  const auto cb = t1.camera.cast<float>();
  for (std::size_t i = 0; i < nn.ab.size(); ++i) {
    const auto& m = nn.ab[i];
    if (!(std::isfinite(m.d2) && m.d1 < o.ratio * m.d2)) continue;
    if (o.mutual && nn.ba[static_cast<std::size_t>(m.j)] != static_cast<int>(i)) continue;
    // Back to full-resolution pixel centres: x = (x_s + 0.5) / s - 0.5.
    const cv::Point2f pa = (ka[i].pt + cv::Point2f(0.5f, 0.5f)) / s - cv::Point2f(0.5f, 0.5f);
    const cv::Point2f pb = (kb[static_cast<std::size_t>(m.j)].pt + cv::Point2f(0.5f, 0.5f)) / s -
                           cv::Point2f(0.5f, 0.5f);
    const float za = kintraj::detail::bilinear(t.depth_m, pa.x, pa.y);
    const float zb = kintraj::detail::bilinear(t1.depth_m, pb.x, pb.y);
    if (std::isnan(za) || std::isnan(zb)) continue;
    match_3d r;
    r.x_t = {pa.x, pa.y};
    r.x_t1 = {pb.x, pb.y};
    r.delta = cb.back_project(pb.x, pb.y, zb) - ca.back_project(pa.x, pa.y, za);
    if (!(r.delta.norm() <= o.max_motion_m)) continue;
    out.push_back(r);
  }
  return consistent_matches(out, o.consistency_neighbours, o.consistency_m);
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_SIFT_MATCHING_HPP
