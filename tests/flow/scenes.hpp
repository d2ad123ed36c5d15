#ifndef KINTRAJ_TESTS_FLOW_SCENES_HPP
#define KINTRAJ_TESTS_FLOW_SCENES_HPP

// Analytic RGB-D scenes rendered by ray casting, with their exact scene flow.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/flow/rigid_flow.hpp"

namespace kintraj::test_scenes {

/// A smooth random texture on 3-D points: 0.5 + sum of 6 sinusoids, wavelengths 6-20 cm, in [0.1, 0.9].
struct texture {
  std::vector<Eigen::Vector3f> k;
  std::vector<float> phase, amp;
  explicit texture(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> U(0.f, 1.f);
    for (int i = 0; i < 6; ++i) {
      Eigen::Vector3f d(U(rng) - 0.5f, U(rng) - 0.5f, U(rng) - 0.5f);
      const float lambda = 0.06f + 0.14f * U(rng);
      k.push_back(d.normalized() * (2 * 3.14159265f / lambda));
      phase.push_back(6.2831853f * U(rng));
      amp.push_back(0.066f);
    }
  }
  float operator()(const Eigen::Vector3f& X) const {
    float s = 0.5f;
    for (std::size_t i = 0; i < k.size(); ++i) s += amp[i] * std::sin(k[i].dot(X) + phase[i]);
    return s;
  }
};

/// A plane patch n.X = n.p0 bounded to |local x|, |local y| <= half (in the plane's rest pose),
/// moved rigidly: X' = R (X - p0) + p0 + t.
struct plane {
  Eigen::Vector3f p0{0, 0, 1.5f};
  Eigen::Vector3f n{0, 0, 1};
  float half = 1e9f;  // metres; a large value means unbounded
  float faint_beyond_z = std::numeric_limits<float>::infinity();  // rest-pose depth beyond which the texture fades
  float far_contrast = 0.f;  // the texture's contrast beyond faint_beyond_z (0: flat 0.5)
  Eigen::Matrix3f R = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t = Eigen::Vector3f::Zero();
  texture tex{1};

  Eigen::Vector3f move(const Eigen::Vector3f& X) const { return R * (X - p0) + p0 + t; }
  // Hit of the ray through d (z = 1) with the plane at rest (moved = false) or moved;
  // returns the rest-pose point hit and the depth, or depth = inf on a miss.
  float hit(const Eigen::Vector3f& d, bool moved, Eigen::Vector3f& rest) const {
    const Eigen::Vector3f nn = moved ? Eigen::Vector3f(R * n) : n;
    const Eigen::Vector3f pp = moved ? Eigen::Vector3f(p0 + t) : p0;
    const float den = nn.dot(d);
    if (std::abs(den) < 1e-6f) return std::numeric_limits<float>::infinity();
    const float s = nn.dot(pp) / den;
    if (!(s > 0)) return std::numeric_limits<float>::infinity();
    const Eigen::Vector3f X = s * d;
    rest = moved ? Eigen::Vector3f(R.transpose() * (X - p0 - t) + p0) : X;
    const Eigen::Vector3f l = rest - p0;
    if (std::abs(l.x()) > half || std::abs(l.y()) > half) return std::numeric_limits<float>::infinity();
    return X.z();
  }
};

struct scene {
  rgbd_frame t, t1;
  scene_flow_field truth;  // NaN where frame t sees nothing
};

inline pinhole_camera<double> test_camera(int w, int h, double f = 100.0) {
  return {f, f, (w - 1) / 2.0, (h - 1) / 2.0, 1000.0};
}

/// Renders the planes (nearest hit wins) into frames t and t+1 and the true flow of frame t.
/// `f`: focal length in pixels (100 by default; larger keeps the 6-20 cm texture wavelengths
/// well above the pixel size at half resolution, where DIS and the odometry work).
inline scene render(int w, int h, const std::vector<plane>& planes, double f = 100.0) {
  scene s;
  const auto cam = test_camera(w, h, f);
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  for (rgbd_frame* f : {&s.t, &s.t1}) {
    f->camera = cam;
    f->intensity = image<float>(w, h, 0.f);
    f->depth_m = image<float>(w, h, nan);
  }
  s.truth = scene_flow_field(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3f d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1.f);
      for (int moved = 0; moved < 2; ++moved) {
        float best = std::numeric_limits<float>::infinity();
        Eigen::Vector3f rest_best = Eigen::Vector3f::Zero();
        const plane* pb = nullptr;
        for (const auto& p : planes) {
          Eigen::Vector3f rest;
          const float z = p.hit(d, moved != 0, rest);
          if (z < best) {
            best = z;
            rest_best = rest;
            pb = &p;
          }
        }
        if (!pb) continue;
        rgbd_frame& f = moved ? s.t1 : s.t;
        const float tex = std::clamp(pb->tex(rest_best), 0.f, 1.f);
        f.intensity(x, y) = rest_best.z() > pb->faint_beyond_z ? 0.5f + pb->far_contrast * (tex - 0.5f) : tex;
        f.depth_m(x, y) = best;
        if (!moved) s.truth.set(x, y, pb->move(rest_best) - rest_best);
      }
    }
  return s;
}

/// A fronto-parallel textured plane at depth z moving by `t` and rotating `rot_deg` about the
/// vertical axis through its centre.
inline scene textured_plane(int w, int h, float z, const Eigen::Vector3f& t, float rot_deg, unsigned seed,
                            double f = 100.0) {
  plane p;
  p.p0 = {0, 0, z};
  p.t = t;
  p.R = Eigen::AngleAxisf(rot_deg * 3.14159265f / 180.f, Eigen::Vector3f::UnitY()).toRotationMatrix();
  p.tex = texture(seed);
  return render(w, h, {p}, f);
}

/// A rigid motion: rotation by `yaw_deg` about the vertical axis, then translation `t` (metres).
inline flow::rigid_motion camera_moves(const Eigen::Vector3d& t, double yaw_deg) {
  return {Eigen::AngleAxisd(yaw_deg * 3.14159265358979 / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix(), t};
}

/// A static scene (three textured planes: a wall at 2.5 m, a slanted board, a small box face)
/// seen from a camera that moved by `camera_motion` (camera t+1's pose in frame t's
/// coordinates): the planes are moved by its inverse, which is what the camera sees.
inline scene static_scene_moving_camera(int w, int h, const flow::rigid_motion& camera_motion, double f = 100.0) {
  const flow::rigid_motion T = camera_motion.inverse();
  std::vector<plane> planes(3);
  planes[0].p0 = {0.f, 0.f, 2.5f};
  planes[0].tex = texture(3);
  planes[1].p0 = {-0.3f, 0.1f, 1.6f};
  planes[1].n = Eigen::Vector3f(0.3f, 0.f, -1.f).normalized();
  planes[1].half = 0.35f;
  planes[1].tex = texture(8);
  planes[2].p0 = {0.35f, -0.1f, 1.2f};
  planes[2].half = 0.15f;
  planes[2].tex = texture(13);
  for (auto& p : planes) {
    // plane::move is X' = R (X - p0) + p0 + t_p; for X' = R X + t: t_p = R p0 + t - p0.
    p.R = T.R.cast<float>();
    p.t = T.R.cast<float>() * p.p0 + T.t.cast<float>() - p.p0;
  }
  return render(w, h, planes, f);
}

/// Mean |v - truth| over pixels at least `border` px inside the image where both exist.
inline double mean_epe(const scene_flow_field& v, const scene_flow_field& truth, int border) {
  double s = 0;
  long n = 0;
  for (int y = border; y < v.height() - border; ++y)
    for (int x = border; x < v.width() - border; ++x)
      if (v.valid(x, y) && truth.valid(x, y)) {
        s += (v(x, y) - truth(x, y)).cast<double>().norm();
        ++n;
      }
  return n ? s / static_cast<double>(n) : std::numeric_limits<double>::infinity();
}

}  // namespace kintraj::test_scenes

#endif
