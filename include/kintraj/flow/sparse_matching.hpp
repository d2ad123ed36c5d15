#ifndef KINTRAJ_FLOW_SPARSE_MATCHING_HPP
#define KINTRAJ_FLOW_SPARSE_MATCHING_HPP

/// \file
/// The sparse-matching data term: SIFT matches lifted to 3-D pull the flow of the pixels
/// around them (Quiroga et al. 2014, Sec. 3.2; after Brox & Malik's descriptor term).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/flow/charbonnier.hpp"
#include "kintraj/flow/concepts.hpp"
#include "kintraj/flow/linearisation.hpp"
#include "kintraj/flow/pyramid.hpp"
#include "kintraj/flow/sift_matching.hpp"

namespace kintraj::flow {

/// weight * Psi_m(|delta_3D(x) - v(x)|^2) for the pixels x near a match, three residuals
/// r_i = v_i - delta_i with J_r_v = e_i (exactly linear).
///
/// Neighbourhood: at every pyramid level, the pixels of frame t within a square of
/// `radius` level pixels (Chebyshev distance) around the match's position x_t, whose depth
/// is within `depth_tolerance_m` of the depth at x_t (so a match never spreads across a
/// depth edge); a pixel near several matches takes the nearest one.
/// `begin_pair` computes the matches with `sift_matches_3d` unless `use_given_matches`;
/// a term with weight 0 skips the matching altogether.
template <class P = charbonnier<float>>
  requires Penalty<P>
struct sparse_matching {
  static constexpr int residual_count = 3;
  P penalty{};                      ///< Psi_m, on squared 3-D distances (m^2)
  float weight = 1.f;               ///< multiplies the term at full resolution; 0 turns it (and SIFT) off
  float level_gain = 2.f;           ///< the weight at level k is weight * level_gain^k (coarse levels lean on matches)
  int radius = 2;                   ///< neighbourhood half-size, level pixels
  float depth_tolerance_m = 0.05f;  ///< neighbours must be this close in depth to the match
  sift_match_options matching{};
  bool use_given_matches = false;   ///< keep `matches` as set by the user
  std::vector<match_3d> matches{};  ///< the current pair's matches (full-resolution pixels)

  image<float> dx{}, dy{}, dz{};  ///< this level's rasterised delta_3D; NaN = no match near

  void begin_pair(const rgbd_frame& t, const rgbd_frame& t1) {
    if (use_given_matches) return;
    matches.clear();
    if (weight > 0) matches = sift_matches_3d(t, t1, matching);
  }

  void begin_level(const level_data& lvl) {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    const int w = lvl.width(), h = lvl.height();
    dx = image<float>(w, h, nan);
    dy = image<float>(w, h, nan);
    dz = image<float>(w, h, nan);
    if (weight <= 0 || matches.empty()) return;
    image<float> best(w, h, std::numeric_limits<float>::infinity());
    for (const auto& m : matches) {
      const float mx = (m.x_t.x() + 0.5f) * lvl.scale_x - 0.5f, my = (m.x_t.y() + 0.5f) * lvl.scale_y - 0.5f;
      const int cx = static_cast<int>(std::lround(mx)), cy = static_cast<int>(std::lround(my));
      if (!lvl.Z1.contains(cx, cy)) continue;
      const float zc = lvl.Z1(cx, cy);
      if (std::isnan(zc)) continue;
      for (int y = std::max(cy - radius, 0); y <= std::min(cy + radius, h - 1); ++y)
        for (int x = std::max(cx - radius, 0); x <= std::min(cx + radius, w - 1); ++x) {
          const float z = lvl.Z1(x, y);
          if (!(std::abs(z - zc) <= depth_tolerance_m)) continue;
          const float d2 = (x - mx) * (x - mx) + (y - my) * (y - my);
          if (d2 >= best(x, y)) continue;
          best(x, y) = d2;
          dx(x, y) = m.delta.x();
          dy(x, y) = m.delta.y();
          dz(x, y) = m.delta.z();
        }
    }
  }

  float level_weight(const level_data& lvl) const noexcept {
    return weight * std::pow(level_gain, static_cast<float>(lvl.level));
  }

  bool linearise(const level_data&, const pixel_state& px, linear_residual* out) const noexcept {
    if (dx.empty() || std::isnan(dx(px.x, px.y))) return false;
    const float d[3] = {dx(px.x, px.y), dy(px.x, px.y), dz(px.x, px.y)};
    for (int i = 0; i < 3; ++i) {
      out[i].r = px.v[i] - d[i];
      out[i].J_r_v = Eigen::RowVector3f::Unit(i);
    }
    return true;
  }
};

static_assert(DataTerm<sparse_matching<>>);

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_SPARSE_MATCHING_HPP
