#ifndef KINTRAJ_SYNTH_RENDER_HPP
#define KINTRAJ_SYNTH_RENDER_HPP

/// \file
/// A per-pixel ray caster for scenes of rigid primitives (ellipsoids, capsules,
/// planes) with solid procedural textures fixed to each primitive's own frame,
/// so a surface point keeps its colour when its part moves (brightness constancy).
/// Besides colour and depth it reports, per pixel, which primitive was hit and
/// where in that primitive's frame: the data that exact scene flow needs.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/detail/openmp.hpp"
#include "kintraj/synth/random.hpp"

namespace kintraj::synth {

/// A surface's look: an albedo `base` (linear, 8-bit units, R G B) modulated by a
/// solid texture of four plane waves in the primitive's frame,
///   albedo(p) = base (1 + contrast / 2 * sum_i sin(k_i . p + phi_i)),   p in metres.
struct appearance {
  Eigen::Vector3f base{170.f, 170.f, 170.f};
  float contrast = 0.2f;
  std::array<Eigen::Vector4f, 4> waves{};  ///< (k_x, k_y, k_z) rad/m and phase phi (rad)

  /// The texture factor at p (1 + contrast / 2 * sum of the waves).
  float texture(const Eigen::Vector3f& p) const noexcept {
    float s = 0.f;
    for (const auto& w : waves) s += std::sin(w.x() * p.x() + w.y() * p.y() + w.z() * p.z() + w.w());
    return 1.f + 0.5f * contrast * s;
  }
};

/// An appearance whose four waves have random directions, wavelengths in
/// [wavelength_m, 2 wavelength_m] and random phases, drawn from `seed`.
inline appearance make_appearance(const Eigen::Vector3f& base, float contrast, double wavelength_m, std::uint64_t seed) {
  if (!(wavelength_m > 0)) throw invalid_argument("make_appearance: wavelength_m must be > 0");
  appearance a;
  a.base = base;
  a.contrast = contrast;
  for (std::uint64_t i = 0; i < 4; ++i) {
    const double z = 2 * uniform01(mix({seed, i, 1})) - 1, phi = 2 * 3.14159265358979 * uniform01(mix({seed, i, 2}));
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const double k = 2 * 3.14159265358979 / (wavelength_m * (1 + uniform01(mix({seed, i, 3}))));
    a.waves[i] = Eigen::Vector4f(float(k * r * std::cos(phi)), float(k * r * std::sin(phi)), float(k * z),
                                 float(2 * 3.14159265358979 * uniform01(mix({seed, i, 4}))));
  }
  return a;
}

/// The shapes the ray caster knows, each in its own frame.
enum class shape_kind : std::uint8_t {
  ellipsoid,  ///< centred at the origin, semi-axes size = (a, b, c)
  capsule,    ///< points within size.x() of the segment from the origin to (0, 0, size.y())
  plane       ///< the plane z = 0, visible from both sides
};

/// A rigid primitive: its frame maps to the camera frame by X = R p + t.
struct primitive {
  shape_kind kind = shape_kind::ellipsoid;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  ///< see shape_kind
  int look = 0;                                    ///< index into scene::looks

  /// The camera-frame position of the point with primitive coordinates p.
  Eigen::Vector3d to_camera(const Eigen::Vector3d& p) const { return R * p + t; }
  /// A bounding sphere (centre in the camera frame, radius); infinite for planes.
  std::pair<Eigen::Vector3d, double> bounding_sphere() const {
    switch (kind) {
      case shape_kind::ellipsoid: return {t, size.maxCoeff()};
      case shape_kind::capsule: return {to_camera({0, 0, size.y() / 2}), size.y() / 2 + size.x()};
      default: return {t, std::numeric_limits<double>::infinity()};
    }
  }
};

/// A scene: primitives (their order is their identity across frames), looks,
/// and a directional light.  Shading is mild Lambertian:
///   colour = albedo (ambient + diffuse max(0, n . l)),  l the unit direction toward the light.
struct scene {
  std::vector<primitive> parts;
  std::vector<appearance> looks;
  Eigen::Vector3d light = Eigen::Vector3d(-0.3, -0.6, -1.0).normalized();
  float ambient = 0.65f;
  float diffuse = 0.35f;
  float gain = 1.f;  ///< overall exposure
};

/// The first surface along the ray through pixel (u, v).
struct ray_hit {
  double depth_m = std::numeric_limits<double>::quiet_NaN();  ///< along the optical axis; NaN = nothing
  int part = -1;                                              ///< index into scene::parts, -1 = nothing
  Eigen::Vector3d local = Eigen::Vector3d::Zero();            ///< hit point in the part's frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();           ///< unit outward normal, camera frame
  bool valid() const noexcept { return part >= 0; }
};

namespace detail {
/// Smallest t > 0 with |o + t d - c|^2 = r^2, or +inf.
inline double ray_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d oc = o - c;
  const double a = d.squaredNorm(), b = oc.dot(d), k = oc.squaredNorm() - r * r;
  const double h = b * b - a * k;
  if (h < 0) return std::numeric_limits<double>::infinity();
  const double s = std::sqrt(h);
  double t = (-b - s) / a;
  if (t <= 0) t = (-b + s) / a;
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

/// Ray (o, d) in the primitive's frame against its shape: t (+inf = miss) and local normal.
inline double intersect_local(const primitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                              Eigen::Vector3d& n_local) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (p.kind) {
    case shape_kind::ellipsoid: {
      const Eigen::Vector3d inv = p.size.cwiseInverse();
      const double t = ray_sphere(o.cwiseProduct(inv), d.cwiseProduct(inv), Eigen::Vector3d::Zero(), 1.0);
      if (t == inf) return inf;
      n_local = (o + t * d).cwiseProduct(inv).cwiseProduct(inv).normalized();  // gradient of x^2/a^2 + ...
      return t;
    }
    case shape_kind::capsule: {
      const double r = p.size.x(), len = p.size.y();
      const double a = d.x() * d.x() + d.y() * d.y();
      double t = inf;
      if (a > 1e-14) {  // infinite cylinder x^2 + y^2 = r^2
        const double b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
        const double h = b * b - a * c;
        if (h < 0) return inf;
        const double tc = (-b - std::sqrt(h)) / a;
        const double z = o.z() + tc * d.z();
        if (tc > 0 && z >= 0 && z <= len) {
          n_local = Eigen::Vector3d(o.x() + tc * d.x(), o.y() + tc * d.y(), 0) / r;
          return tc;
        }
        // Outside the straight part the first hit is on the cap at that end.
        const Eigen::Vector3d cap(0, 0, z < 0 ? 0 : len);
        t = ray_sphere(o, d, cap, r);
        if (t < inf) n_local = (o + t * d - cap) / r;
        return t;
      }
      for (const double zc : {0.0, len}) {
        const double tc = ray_sphere(o, d, Eigen::Vector3d(0, 0, zc), r);
        if (tc < t) {
          t = tc;
          n_local = (o + t * d - Eigen::Vector3d(0, 0, zc)) / r;
        }
      }
      return t;
    }
    case shape_kind::plane: {
      if (std::abs(d.z()) < 1e-14) return inf;
      const double t = -o.z() / d.z();
      if (!(t > 0)) return inf;
      n_local = Eigen::Vector3d(0, 0, d.z() < 0 ? 1 : -1);  // faces the ray
      return t;
    }
  }
  return inf;
}
}  // namespace detail

/// Casts the camera ray through pixel (u, v) (direction ((u-cx)/fx, (v-cy)/fy, 1),
/// so the ray parameter is the depth) against every primitive; keeps hits nearer
/// than `max_depth_m`.
inline ray_hit cast_ray(const std::vector<primitive>& parts, const pinhole_camera<double>& cam, double u, double v,
                        double max_depth_m = std::numeric_limits<double>::infinity()) {
  const Eigen::Vector3d d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
  ray_hit best;
  double t_best = max_depth_m;
  Eigen::Vector3d n;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const primitive& p = parts[i];
    const Eigen::Vector3d o_l = p.R.transpose() * (-p.t), d_l = p.R.transpose() * d;
    const double t = detail::intersect_local(p, o_l, d_l, n);
    if (t < t_best) {
      t_best = t;
      best.part = static_cast<int>(i);
      best.depth_m = t;
      best.local = o_l + t * d_l;
      best.normal = p.R * n;
    }
  }
  return best;
}

/// The shaded colour (linear, 8-bit units) of a hit, and |cos| of the incidence angle.
inline Eigen::Vector3f shade(const scene& s, const pinhole_camera<double>& cam, double u, double v, const ray_hit& h,
                             float* cos_incidence = nullptr) {
  const appearance& a = s.looks.at(static_cast<std::size_t>(s.parts[static_cast<std::size_t>(h.part)].look));
  const float tex = a.texture(h.local.cast<float>());
  const float lambert = static_cast<float>(std::max(0.0, h.normal.dot(s.light)));
  if (cos_incidence) {
    const Eigen::Vector3d ray = Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0).normalized();
    *cos_incidence = static_cast<float>(std::abs(h.normal.dot(ray)));
  }
  return a.base * (tex * s.gain * (s.ambient + s.diffuse * lambert));
}

/// Everything a noise-free render produces, per pixel.
struct render_buffers {
  image<float> depth;            ///< metres along the optical axis, NaN = nothing hit
  image<float> cos_incidence;    ///< |n . ray| in [0, 1]
  image<float> r, g, b;          ///< shaded colour, linear 8-bit units (may exceed 255 before clamping)
  image<std::int16_t> part;      ///< index into scene::parts, -1 = nothing
  image<Eigen::Vector3f> local;  ///< hit point in the part's frame (metres)

  void resize(int w, int h) {
    if (depth.width() == w && depth.height() == h) return;
    depth = image<float>(w, h);
    cos_incidence = image<float>(w, h);
    r = image<float>(w, h);
    g = image<float>(w, h);
    b = image<float>(w, h);
    part = image<std::int16_t>(w, h);
    local = image<Eigen::Vector3f>(w, h, Eigen::Vector3f::Zero());
  }
  int width() const noexcept { return depth.width(); }
  int height() const noexcept { return depth.height(); }
};

/// Renders `s` into `out` (w x h pixels, camera `cam`), one ray per pixel centre.
///
/// `is_static` (optional) marks the primitives that never move.  With it and no
/// `background`, only the static primitives are cast (this makes a background);
/// with both, the static ones are not cast again: each pixel starts from
/// `background` (same size) and only the others are tested.  Every bounded
/// primitive is tested only over the pixel box its bounding sphere projects to.
/// Rows run in parallel (OpenMP); the result does not depend on the thread count.
inline void render(const scene& s, const pinhole_camera<double>& cam, int w, int h, render_buffers& out,
                   const render_buffers* background = nullptr, const std::vector<bool>* is_static = nullptr) {
  if (w <= 0 || h <= 0) throw invalid_argument("render: image size must be positive");
  if (background && (background->width() != w || background->height() != h))
    throw invalid_argument("render: background buffers have the wrong size");
  if (s.parts.size() > 32000) throw invalid_argument("render: too many primitives");
  for (const auto& p : s.parts)
    if (p.look < 0 || static_cast<std::size_t>(p.look) >= s.looks.size())
      throw invalid_argument("render: a primitive refers to a look that does not exist");
  out.resize(w, h);
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();

  // Pixel box of each primitive to cast: x/z and y/z are monotone in x, y and z on
  // the bounding box of the bounding sphere (z > 0), so its corners bound them.
  struct candidate {
    std::size_t index;
    int x0, x1, y0, y1;
    Eigen::Matrix3d Rt;
    Eigen::Vector3d o;
  };
  std::vector<candidate> cands;
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    const bool stat = is_static && i < is_static->size() && (*is_static)[i];
    if (is_static && (background ? stat : !stat)) continue;
    const primitive& p = s.parts[i];
    candidate c{i, 0, w - 1, 0, h - 1, p.R.transpose(), p.R.transpose() * (-p.t)};
    const auto [ctr, rad] = p.bounding_sphere();
    if (std::isfinite(rad)) {
      const double zmin = ctr.z() - rad, zmax = ctr.z() + rad;
      if (zmax <= 0) continue;
      if (zmin > 1e-3) {
        double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
        for (const double z : {zmin, zmax})
          for (const double sx : {-1.0, 1.0}) {
            u0 = std::min(u0, cam.fx * (ctr.x() + sx * rad) / z + cam.cx);
            u1 = std::max(u1, cam.fx * (ctr.x() + sx * rad) / z + cam.cx);
            v0 = std::min(v0, cam.fy * (ctr.y() + sx * rad) / z + cam.cy);
            v1 = std::max(v1, cam.fy * (ctr.y() + sx * rad) / z + cam.cy);
          }
        c.x0 = static_cast<int>(std::max(0.0, std::floor(u0)));
        c.x1 = static_cast<int>(std::min(w - 1.0, std::ceil(u1)));
        c.y0 = static_cast<int>(std::max(0.0, std::floor(v0)));
        c.y1 = static_cast<int>(std::min(h - 1.0, std::ceil(v1)));
        if (c.x0 > c.x1 || c.y0 > c.y1) continue;
      }
    }
    cands.push_back(c);
  }

  KINTRAJ_OMP(parallel for schedule(dynamic, 8))
  for (int y = 0; y < h; ++y) {
    std::vector<const candidate*> row;
    row.reserve(cands.size());
    for (const auto& c : cands)
      if (y >= c.y0 && y <= c.y1) row.push_back(&c);
    if (background) {
      std::copy(background->depth.row(y), background->depth.row(y) + w, out.depth.row(y));
      std::copy(background->cos_incidence.row(y), background->cos_incidence.row(y) + w, out.cos_incidence.row(y));
      std::copy(background->r.row(y), background->r.row(y) + w, out.r.row(y));
      std::copy(background->g.row(y), background->g.row(y) + w, out.g.row(y));
      std::copy(background->b.row(y), background->b.row(y) + w, out.b.row(y));
      std::copy(background->part.row(y), background->part.row(y) + w, out.part.row(y));
      std::copy(background->local.row(y), background->local.row(y) + w, out.local.row(y));
    } else {
      std::fill(out.depth.row(y), out.depth.row(y) + w, nan);
      std::fill(out.cos_incidence.row(y), out.cos_incidence.row(y) + w, 0.f);
      std::fill(out.r.row(y), out.r.row(y) + w, 0.f);
      std::fill(out.g.row(y), out.g.row(y) + w, 0.f);
      std::fill(out.b.row(y), out.b.row(y) + w, 0.f);
      std::fill(out.part.row(y), out.part.row(y) + w, std::int16_t(-1));
      std::fill(out.local.row(y), out.local.row(y) + w, Eigen::Vector3f::Zero());
    }
    if (row.empty()) continue;
    int xa = w, xb = -1;
    for (const candidate* c : row) {
      xa = std::min(xa, c->x0);
      xb = std::max(xb, c->x1);
    }
    for (int x = xa; x <= xb; ++x) {
      const Eigen::Vector3d d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1.0);
      double t_best = std::isnan(out.depth(x, y)) ? std::numeric_limits<double>::infinity() : out.depth(x, y);
      ray_hit best;
      Eigen::Vector3d n;
      for (const candidate* c : row) {
        if (x < c->x0 || x > c->x1) continue;
        const Eigen::Vector3d d_l = c->Rt * d;
        const double t = detail::intersect_local(s.parts[c->index], c->o, d_l, n);
        if (t < t_best) {
          t_best = t;
          best.part = static_cast<int>(c->index);
          best.depth_m = t;
          best.local = c->o + t * d_l;
          best.normal = s.parts[c->index].R * n;
        }
      }
      if (!best.valid()) continue;
      float ci = 0.f;
      const Eigen::Vector3f col = shade(s, cam, x, y, best, &ci);
      out.depth(x, y) = static_cast<float>(best.depth_m);
      out.cos_incidence(x, y) = ci;
      out.r(x, y) = col.x();
      out.g(x, y) = col.y();
      out.b(x, y) = col.z();
      out.part(x, y) = static_cast<std::int16_t>(best.part);
      out.local(x, y) = best.local.cast<float>();
    }
  }
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_RENDER_HPP
