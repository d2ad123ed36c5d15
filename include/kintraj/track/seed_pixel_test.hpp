#ifndef KINTRAJ_TRACK_SEED_PIXEL_TEST_HPP
#define KINTRAJ_TRACK_SEED_PIXEL_TEST_HPP

/// \file
/// `seed_pixel_test`: for a fixed camera, is a track a static surface point that the flow let
/// drift?  Decided by what its first pixel sees over the track's frames, not by the track.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/sensor_noise.hpp"
#include "kintraj/core/trajectory.hpp"

namespace kintraj::track {

/// A static-camera test on the track's seed pixel.  With the camera fixed, the pixel where a
/// track starts sees the same surface for the whole track when the tracked point is static,
/// however far noisy flow lets the track's own pixel path drift; when the point moves, the seed
/// pixel soon sees something else (another part of the surface, the background behind it).
/// So, with m_k the means over the (2r+1) x (2r+1) patch around the seed pixel x_0 (clamped
/// to the image; NaN depths left out) in the track's k-th frame, frame k *differs* from the
/// seed frame when
///   |m_k(I) - m_0(I)| > intensity_change, or
///   |m_k(Z) - m_0(Z)| > z_score * sqrt(1/N_0 + 1/N_k) * sigma_z(m_0(Z))
/// (N the patch's pixels with depth; the difference of two means of N independent readings),
/// or depth appears or vanishes in the patch; the track is static unless `changed_frames`
/// frames in a row (among k = 1..n-1) differ.  The error to bound is the track's, not the
/// frame's: a static track of the tracker's 15 points makes 14 comparisons, each two-sided, so
/// z_score = Phi^-1(1 - 0.01 / 28) = 3.38 calls at most 1 % of static tracks moving
/// (Bonferroni; 3.09, the first value, bounded each frame at 1e-3 one-sided, about 3 % per
/// track).  `changed_frames` 2 forgives a real sensor's one-frame outliers (a point that moves
/// leaves its seed pixel for good), but a slowly moving body point's patch also differs in
/// single frames only, and recognition lost those tracks (docs/results.md): 1 by default.
/// `intensity_change` 0.03 is half the motion region's per-pixel 0.06
/// (`flow::motion_region_params`), the patch mean being three times steadier than a pixel.
/// Measured (docs/trajectories.md): on the renderer's wall at 2x Kinect v1 noise it tells
/// drifting static tracks from every moving one.  Only for a fixed camera: a moving camera
/// changes every pixel.
/// Laws (tests/track/seed_pixel_test.cpp): a static noisy scene gives static tracks whatever
/// their pixel paths, false changes at the normal model's rate (fewer with two frames in a
/// row); a textured surface translating across the image, or one moving in depth, gives moving
/// ones; depth vanishing at the seed pixel is a change (for one frame, not with
/// `changed_frames` 2); a track of fewer than two points is static; a track without pixels is
/// never called static (nothing to look at).
struct seed_pixel_test {
  sensor_noise noise{};          ///< axial depth noise (Kinect v1; `scale` as calibrated per video)
  double z_score = 3.38;         ///< normal quantile of the depth bound (1 % of static 15-point tracks called moving)
  float intensity_change = 0.03f;  ///< largest change of the patch's mean intensity (intensity in [0, 1])
  int radius_px = 1;             ///< patch half-size r: (2r+1)^2 pixels
  int changed_frames = 1;        ///< frames in a row that must differ for a track to move (1: any one frame)

  /// Throws `invalid_argument` on a bad noise model or a negative / NaN parameter.
  void validate() const {
    noise.validate();
    if (!(z_score > 0) || !(intensity_change > 0) || radius_px < 0 || changed_frames < 1)
      throw invalid_argument("seed_pixel_test: z_score and intensity_change must be > 0, radius_px >= 0, changed_frames >= 1");
  }

  /// The means over the patch around a seed pixel in one frame: what `unchanged` compares.
  struct patch_mean {
    double intensity = 0, depth = 0;
    int depth_count = 0;  ///< pixels of the patch with depth
  };

  /// The patch means around pixel `seed` (rounded to the nearest pixel) in `f`.
  patch_mean patch_at(const rgbd_frame& f, const Eigen::Vector2f& seed) const {
    return mean_at(f, static_cast<int>(std::lround(seed.x())), static_cast<int>(std::lround(seed.y())));
  }

  /// Whether `b` (a later frame's patch) shows what `a` (the seed frame's) showed: the two
  /// bounds of the class comment hold and depth neither appeared nor vanished.
  bool unchanged(const patch_mean& a, const patch_mean& b) const {
    if (std::abs(b.intensity - a.intensity) > intensity_change) return false;
    if ((a.depth_count == 0) != (b.depth_count == 0)) return false;
    if (a.depth_count > 0) {
      const double sd = std::sqrt(1.0 / a.depth_count + 1.0 / b.depth_count) * noise.sigma_m(a.depth);
      if (std::abs(b.depth - a.depth) > z_score * sd) return false;
    }
    return true;
  }

  /// Whether `t` is a static point: `frame(k)` is the frame of the track's point k
  /// (k = 0..points.size()-1), all of one size.  Throws `invalid_argument` when a frame's size
  /// differs from the first.  (`seed_pixel_register` decides the same while frames stream by.)
  template <class FrameAt>
    requires std::invocable<FrameAt&, std::size_t>
  bool is_static(const trajectory& t, FrameAt&& frame) const {
    if (t.pixels.empty() || t.pixels.size() != t.points.size()) return false;
    if (t.points.size() < 2) return true;
    const rgbd_frame& f0 = frame(std::size_t{0});
    const patch_mean a = patch_at(f0, t.pixels.front());
    int run = 0;  // frames in a row that differ, up to k
    for (std::size_t k = 1; k < t.points.size(); ++k) {
      const rgbd_frame& fk = frame(k);
      if (fk.width() != f0.width() || fk.height() != f0.height())
        throw invalid_argument("seed_pixel_test: the track's frames differ in size");
      run = unchanged(a, patch_at(fk, t.pixels.front())) ? 0 : run + 1;
      if (run >= changed_frames) return false;
    }
    return true;
  }

 private:
  patch_mean mean_at(const rgbd_frame& f, int x0, int y0) const {
    patch_mean m;
    int n = 0;
    for (int dy = -radius_px; dy <= radius_px; ++dy)
      for (int dx = -radius_px; dx <= radius_px; ++dx) {
        const int x = std::clamp(x0 + dx, 0, f.width() - 1), y = std::clamp(y0 + dy, 0, f.height() - 1);
        m.intensity += f.intensity(x, y);
        ++n;
        const float z = f.depth_m(x, y);
        if (std::isfinite(z) && z > 0) {
          m.depth += z;
          ++m.depth_count;
        }
      }
    m.intensity /= n;
    if (m.depth_count > 0) m.depth /= m.depth_count;
    return m;
  }
};

/// `seed_pixel_test` for a tracker that sees each frame once: it remembers, for each live track
/// (by id), its seed patch and the first frame whose patch changed, so a finished track is
/// judged without keeping its frames.  Use, per frame k (k from 0, the tracker's frame index):
/// `observe(live, f_k, k)` with the tracks alive before the tracker takes frame k, then the
/// tracker's step (which may judge tracks: `is_static`), then `enrol(live, f_k)` with the
/// tracks alive after it (new seeds enter, finished tracks leave).
/// Law (tests/track/seed_pixel_test.cpp): for every track whose frames were all observed,
/// `is_static(t)` equals `test.is_static(t, frames)`.
class seed_pixel_register {
 public:
  explicit seed_pixel_register(const seed_pixel_test& test = {}) : test_(test) { test_.validate(); }

  const seed_pixel_test& test() const noexcept { return test_; }

  /// Compares frame `k` at the seed pixel of every enrolled track of `live` that has not
  /// changed yet; records `k` as the first change where it is the `changed_frames`-th frame
  /// in a row to differ (frames are observed one after another: a frame other than the one
  /// after the last observed starts the count again).  Throws `invalid_argument` when `f`'s
  /// size is not the size of the frames enrolled so far.
  template <class Tracks>
  void observe(const Tracks& live, const rgbd_frame& f, int k) {
    check_size(f);
    for (const trajectory& t : live) {
      const auto it = entries_.find(t.id);
      if (it == entries_.end() || it->second.first_change <= k || t.pixels.empty()) continue;
      entry& e = it->second;
      const bool differs = !test_.unchanged(e.seed, test_.patch_at(f, t.pixels.front()));
      e.run = differs ? (e.last_observed == k - 1 ? e.run : 0) + 1 : 0;
      e.last_observed = k;
      if (e.run >= test_.changed_frames) e.first_change = k;
    }
  }

  /// Enrols the tracks of `live` not enrolled yet (their seed patch read in `f`, the frame
  /// they start in; a track without pixels has no seed and is not enrolled) and forgets the
  /// enrolled tracks that `live` no longer holds.
  template <class Tracks>
  void enrol(const Tracks& live, const rgbd_frame& f) {
    check_size(f);
    ++generation_;
    for (const trajectory& t : live) {
      if (t.pixels.empty()) continue;
      auto [it, fresh] = entries_.try_emplace(t.id);
      if (fresh) it->second.seed = test_.patch_at(f, t.pixels.front());
      it->second.generation = generation_;
    }
    std::erase_if(entries_, [&](const auto& e) { return e.second.generation != generation_; });
  }

  /// Whether `t` (an enrolled track, observed over all its frames) is static; false for a
  /// track that is not enrolled (nothing was looked at), as a track without pixels never is.
  /// Precondition: `t` is the track enrolled under `t.id` (the same track, grown since).
  bool is_static(const trajectory& t) const {
    const auto it = entries_.find(t.id);
    if (it == entries_.end()) return false;
    return it->second.first_change >= t.end_frame();
  }

  /// Tracks enrolled now.
  std::size_t size() const noexcept { return entries_.size(); }

 private:
  struct entry {
    seed_pixel_test::patch_mean seed{};
    int first_change = std::numeric_limits<int>::max();
    int run = 0;                                           ///< frames in a row that differed, up to last_observed
    int last_observed = std::numeric_limits<int>::min();  ///< the last frame compared
    std::uint64_t generation = 0;
  };

  void check_size(const rgbd_frame& f) {
    if (width_ < 0) {
      width_ = f.width();
      height_ = f.height();
    } else if (f.width() != width_ || f.height() != height_) {
      throw invalid_argument("seed_pixel_register: a frame of " + std::to_string(f.width()) + "x" + std::to_string(f.height()) +
                             " after frames of " + std::to_string(width_) + "x" + std::to_string(height_));
    }
  }

  seed_pixel_test test_;
  std::unordered_map<std::int64_t, entry> entries_;
  std::uint64_t generation_ = 0;
  int width_ = -1, height_ = -1;
};

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_SEED_PIXEL_TEST_HPP
