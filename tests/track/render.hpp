#ifndef KINTRAJ_TESTS_TRACK_RENDER_HPP
#define KINTRAJ_TESTS_TRACK_RENDER_HPP

// Analytic RGB-D scenes for the tracking tests: textured planar layers (discs and
// rectangles) under known rigid motions, rendered by ray casting, with their exact
// scene flow.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"

namespace kintraj::testing_support {

/// A float NaN (no depth, no estimate).
inline constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();

/// A camera for a w x h image with a Kinect-like field of view.
inline pinhole_camera<double> test_camera(int w, int h) {
  const double f = 525.0 * w / 640.0;
  return {f, f, (w - 1) / 2.0, (h - 1) / 2.0, 1000.0};
}

/// A textured planar patch: a disc of `radius`, or a rectangle of half sizes (half_u, half_v),
/// centred at `centre` with in-plane axes e1, e2 (orthonormal; normal e1 x e2).  Per frame it
/// turns by `omega` radians about its normal through its centre and its centre moves by `velocity`.
struct planar_layer {
  Eigen::Vector3d centre{0, 0, 2};
  Eigen::Vector3d e1{1, 0, 0};
  Eigen::Vector3d e2{0, 1, 0};
  bool disc = false;
  double radius = 0.5;
  double half_u = 1.0, half_v = 1.0;
  double omega = 0;                      // rad per frame
  Eigen::Vector3d velocity{0, 0, 0};     // metres per frame
  double texture_phase = 0;

  Eigen::Vector3d normal() const { return e1.cross(e2).normalized(); }
  Eigen::Matrix3d rotation(double t) const { return Eigen::AngleAxisd(omega * t, normal()).toRotationMatrix(); }
  Eigen::Vector3d centre_at(double t) const { return centre + t * velocity; }

  /// Texture: a sum of incommensurate sinusoids of the in-plane coordinates (metres), in [0.1, 0.9].
  double texture(double a, double b) const {
    const double p = texture_phase;
    return 0.5 + 0.18 * std::sin(41 * a + 3 + p) * std::sin(37 * b + p) + 0.12 * std::sin(23 * a + 31 * b + 1 + 2 * p) +
           0.1 * std::sin(71 * a - 53 * b + 3 * p);
  }

  /// The ray parameter s (point s * r) where the ray r hits the patch at frame t, or NaN;
  /// `ab` receives the in-plane coordinates of the hit (in the patch's own, moving, frame).
  double hit(const Eigen::Vector3d& r, double t, Eigen::Vector2d& ab) const {
    const Eigen::Vector3d n = normal();  // unchanged by a rotation about itself
    const Eigen::Vector3d c = centre_at(t);
    const double den = n.dot(r);
    if (std::abs(den) < 1e-12) return std::numeric_limits<double>::quiet_NaN();
    const double s = n.dot(c) / den;
    if (!(s > 0)) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::Vector3d local = rotation(t).transpose() * (s * r - c);
    ab = {local.dot(e1), local.dot(e2)};
    const bool in = disc ? ab.norm() <= radius : (std::abs(ab.x()) <= half_u && std::abs(ab.y()) <= half_v);
    return in ? s : std::numeric_limits<double>::quiet_NaN();
  }

  /// Where the material point at X (on the patch at frame t + 1) was at frame t.
  Eigen::Vector3d moved_back(const Eigen::Vector3d& X, double t) const {
    return centre_at(t) + rotation(t) * rotation(t + 1).transpose() * (X - centre_at(t + 1));
  }

  /// Where the material point at X (on the patch at frame t) is at frame t + 1.
  Eigen::Vector3d moved(const Eigen::Vector3d& X, double t) const {
    return centre_at(t + 1) + rotation(t + 1) * rotation(t).transpose() * (X - centre_at(t));
  }
};

/// A scene of layers; the nearest layer along a ray is seen.
struct layered_scene {
  int width = 320, height = 240;
  std::vector<planar_layer> layers;

  pinhole_camera<double> camera() const { return test_camera(width, height); }

  /// Index of the layer seen at pixel (u, v) at frame t (or -1) and the seen point.
  int trace(int u, int v, double t, Eigen::Vector3d& X, double& value) const {
    const auto cam = camera();
    const Eigen::Vector3d r((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
    int best = -1;
    double best_s = std::numeric_limits<double>::infinity();
    Eigen::Vector2d ab, best_ab;
    for (int i = 0; i < static_cast<int>(layers.size()); ++i) {
      const double s = layers[static_cast<std::size_t>(i)].hit(r, t, ab);
      if (std::isfinite(s) && s < best_s) {
        best_s = s;
        best = i;
        best_ab = ab;
      }
    }
    if (best >= 0) {
      X = best_s * r;
      value = layers[static_cast<std::size_t>(best)].texture(best_ab.x(), best_ab.y());
    }
    return best;
  }

  rgbd_frame frame(int t) const {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    rgbd_frame f;
    f.camera = camera();
    f.intensity = image<float>(width, height, 0.f);
    f.depth_m = image<float>(width, height, nan);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        Eigen::Vector3d X;
        double value = 0;
        if (trace(u, v, t, X, value) >= 0) {
          f.intensity(u, v) = static_cast<float>(value);
          f.depth_m(u, v) = static_cast<float>(X.z());
        }
      }
    return f;
  }

  /// The exact scene flow from frame t to t + 1 on frame t's pixels (NaN where nothing is seen).
  scene_flow_field flow(int t) const {
    scene_flow_field sf(width, height);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        Eigen::Vector3d X;
        double value = 0;
        const int i = trace(u, v, t, X, value);
        if (i >= 0) sf.set(u, v, (layers[static_cast<std::size_t>(i)].moved(X, t) - X).cast<float>());
      }
    return sf;
  }

  /// The exact scene flow from frame t + 1 back to t on frame t + 1's pixels.
  scene_flow_field backward_flow(int t) const {
    scene_flow_field sf(width, height);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        Eigen::Vector3d X;
        double value = 0;
        const int i = trace(u, v, t + 1, X, value);
        if (i >= 0) sf.set(u, v, (layers[static_cast<std::size_t>(i)].moved_back(X, t) - X).cast<float>());
      }
    return sf;
  }

  std::vector<rgbd_frame> frames(int n) const {
    std::vector<rgbd_frame> out;
    for (int t = 0; t < n; ++t) out.push_back(frame(t));
    return out;
  }
  std::vector<scene_flow_field> flows(int n) const {
    std::vector<scene_flow_field> out;
    for (int t = 0; t + 1 < n; ++t) out.push_back(flow(t));
    return out;
  }
};

/// Adds N(0, sigma^2) metres to every component of every estimate (seeded).
inline void add_flow_noise(scene_flow_field& sf, double sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, static_cast<float>(sigma));
  for (auto* plane : {&sf.vx, &sf.vy, &sf.vz})
    for (int y = 0; y < plane->height(); ++y)
      for (int x = 0; x < plane->width(); ++x)
        if (std::isfinite((*plane)(x, y))) (*plane)(x, y) += n(rng);
}

/// A static textured background rectangle filling the view at depth z.
inline planar_layer background_wall(double z, double phase = 0.7) {
  planar_layer l;
  l.centre = {0, 0, z};
  l.half_u = l.half_v = 10.0;
  l.texture_phase = phase;
  return l;
}

/// A disc of radius r at `centre`, tilted by `tilt` radians about the x axis, turning by omega per frame.
inline planar_layer turning_disc(const Eigen::Vector3d& centre, double r, double tilt, double omega) {
  planar_layer l;
  l.centre = centre;
  l.disc = true;
  l.radius = r;
  l.e1 = {1, 0, 0};
  l.e2 = Eigen::Vector3d(0, std::cos(tilt), std::sin(tilt));
  l.omega = omega;
  return l;
}

}  // namespace kintraj::testing_support

#endif  // KINTRAJ_TESTS_TRACK_RENDER_HPP
