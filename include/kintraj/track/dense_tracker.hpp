#ifndef KINTRAJ_TRACK_DENSE_TRACKER_HPP
#define KINTRAJ_TRACK_DENSE_TRACKER_HPP

/// \file
/// `dense_tracker`: dense 3D+t trajectories followed through the scene flow, one
/// frame at a time (Wang et al. 2011, Sec. 2, lifted to 3-D as Castillo et al. do).

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/track/cell_grid.hpp"
#include "kintraj/track/concepts.hpp"
#include "kintraj/track/grid_sampling.hpp"
#include "kintraj/track/median_flow_motion.hpp"
#include "kintraj/track/surface_depth.hpp"
#include "kintraj/track/track_step.hpp"
#include "kintraj/track/trajectory_pruning.hpp"

namespace kintraj::track {

/// What the tracker does when live tracks come together (a converging flow: zoom-out,
/// surfaces sliding behind others).  Seeding never starts a track in an occupied cell; this
/// decides what happens to tracks that *move* together.  Of the tracks involved the oldest
/// (lowest id) goes on; the others stop with `stop_reason::crowded`.
enum class crowding {
  keep_all,        ///< Wang's code: tracks may pile up (the live count is not bounded)
  one_per_cell,    ///< at most one live track per grid cell: live count <= cell count
  min_separation,  ///< live tracks stay >= min_separation_px apart (the default)
};

/// Options of the tracker itself (the policies carry the rest).
struct dense_tracker_options {
  /// `min_separation` loses far fewer tracks than `one_per_cell` on a rotating disc, where
  /// tracks seeded W apart often share a cell after a few frames (docs/trajectories.md has the
  /// numbers), and still bounds the live count: points >= s apart number at most
  /// 2 / (sqrt(3) s^2) per pixel^2 (hexagonal packing), i.e. <= 8 / sqrt(3) ~ 4.6 per W x W cell
  /// for s = W / 2.
  crowding rule = crowding::min_separation;
  /// For `min_separation`, pixels; 0 = half the sampling stride.
  double min_separation_px = 0;
};

/// What happened to the tracks so far: stops by reason and verdicts on finished tracks.
struct tracker_statistics {
  std::size_t frames = 0;  ///< frames pushed
  std::size_t seeded = 0;  ///< tracks started
  std::array<std::size_t, 9> stops{};     ///< indexed by `stop_reason`
  std::array<std::size_t, 4> verdicts{};  ///< indexed by `verdict`

  std::size_t stopped(stop_reason r) const noexcept { return stops[static_cast<std::size_t>(r)]; }
  std::size_t judged(verdict v) const noexcept { return verdicts[static_cast<std::size_t>(v)]; }
};

/// Streams dense trajectories out of RGB-D frames and the scene flow between them.
///
/// Per pushed frame t+1 with the flow v from frame t to t+1 (and optionally the flow b back):
///  1. every live track at (P_t, x_t) proposes d = motion.displacement(v, x_t) and
///     (P_{t+1}, x_{t+1}) = motion.advance(P_t, d, frame_{t+1}); no d stops it (`no_flow`);
///  2. pruning.check(step) may stop it (it then ends at P_t); otherwise the point is appended;
///     a track with pruning.max_steps() steps is complete;
///  3. of tracks that come together (`crowding`), the oldest (lowest id) goes on;
///  4. new tracks start at sampling.seed(frame_{t+1}, cells of live tracks), at
///     back_project(x, Z(x)), with consecutive ids.
/// Every track that stops is judged at once; accepted ones go to the sink in the order they
/// finish.  So a batch run (`track_sequence`) and a stream give the same trajectories.
/// Not thread-safe; a tracker holds no reference to the frames pushed.
template <SamplingPolicy Sampling = grid_sampling, MotionPolicy Motion = median_flow_motion,
          PruningPolicy Pruning = trajectory_pruning>
class dense_tracker {
 public:
  explicit dense_tracker(Sampling sampling = {}, Motion motion = {}, Pruning pruning = {},
                         dense_tracker_options options = {})
      : sampling_(std::move(sampling)), motion_(std::move(motion)), pruning_(std::move(pruning)), options_(options) {
    if (static_cast<int>(sampling_.stride()) < 1) throw invalid_argument("dense_tracker: sampling stride must be >= 1");
    if (static_cast<int>(pruning_.max_steps()) < 0) throw invalid_argument("dense_tracker: max_steps must be >= 0");
    if constexpr (requires { pruning_.validate(); }) pruning_.validate();
  }

  /// Starts on `frame` (no flow into it): flushes any live tracks (`end_of_stream`) to
  /// `sink`, then seeds.  Use it for the first frame, and after a gap in the stream.
  template <std::invocable<trajectory&&> Sink>
  void push(const rgbd_frame& frame, Sink&& sink) {
    check_frame(frame);
    flush(sink);
    ++frame_;
    ++stats_.frames;
    width_ = frame.width();
    height_ = frame.height();
    seed(frame);
  }

  /// Advances the live tracks to `frame` (frame t+1) through `forward` (the scene flow from
  /// the previous frame t to it, on frame t's pixels; `backward`, if given, from t+1 to t on
  /// frame t+1's pixels), sends the tracks that finish to `sink`, then seeds.  The first push
  /// ignores the flows (there is nothing to advance).  Throws `invalid_argument` when the sizes
  /// of frame, flows and previous frame differ.
  template <std::invocable<trajectory&&> Sink>
  void push(const rgbd_frame& frame, const scene_flow_field& forward, const scene_flow_field* backward, Sink&& sink) {
    if (frame_ < 0) return push(frame, sink);
    check_frame(frame);
    if (frame.width() != width_ || frame.height() != height_)
      throw invalid_argument("dense_tracker: frame is " + dims(frame.width(), frame.height()) +
                             " but the previous frame was " + dims(width_, height_));
    if (forward.width() != width_ || forward.height() != height_)
      throw invalid_argument("dense_tracker: forward flow is " + dims(forward.width(), forward.height()) +
                             " but the frames are " + dims(width_, height_));
    if (backward && (backward->width() != width_ || backward->height() != height_))
      throw invalid_argument("dense_tracker: backward flow is " + dims(backward->width(), backward->height()) +
                             " but the frames are " + dims(width_, height_));
    ++frame_;
    ++stats_.frames;
    advance(frame, forward, backward, sink);
    seed(frame);
  }

  /// `push(frame, sink)` returning the finished trajectories.
  std::vector<trajectory> push(const rgbd_frame& frame) {
    std::vector<trajectory> out;
    push(frame, [&](trajectory&& t) { out.push_back(std::move(t)); });
    return out;
  }

  /// `push(frame, forward, backward, sink)` returning the finished trajectories.
  std::vector<trajectory> push(const rgbd_frame& frame, const scene_flow_field& forward,
                               const scene_flow_field* backward = nullptr) {
    std::vector<trajectory> out;
    push(frame, forward, backward, [&](trajectory&& t) { out.push_back(std::move(t)); });
    return out;
  }

  /// Ends every live track (`end_of_stream`), sending the accepted ones to `sink`.
  template <std::invocable<trajectory&&> Sink>
  void finish(Sink&& sink) {
    flush(sink);
  }

  std::vector<trajectory> finish() {
    std::vector<trajectory> out;
    finish([&](trajectory&& t) { out.push_back(std::move(t)); });
    return out;
  }

  /// The live tracks, oldest first (their last point is in the last pushed frame).
  const std::vector<trajectory>& live() const noexcept { return live_; }
  /// Index of the last pushed frame (0 for the first), -1 before any.
  int frame_index() const noexcept { return frame_; }
  const tracker_statistics& statistics() const noexcept { return stats_; }
  const Sampling& sampling() const noexcept { return sampling_; }
  const Motion& motion() const noexcept { return motion_; }
  const Pruning& pruning() const noexcept { return pruning_; }

 private:
  static std::string dims(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

  static void check_frame(const rgbd_frame& frame) {
    if (frame.intensity.empty()) throw invalid_argument("dense_tracker: empty frame");
    if (!frame.intensity.same_size(frame.depth_m))
      throw invalid_argument("dense_tracker: frame intensity and depth sizes differ");
  }

  template <class Sink>
  void end_track(trajectory&& t, stop_reason why, Sink& sink) {
    ++stats_.stops[static_cast<std::size_t>(why)];
    const verdict v = pruning_.judge(t);
    ++stats_.verdicts[static_cast<std::size_t>(v)];
    if (v == verdict::accepted) sink(std::move(t));
  }

  template <class Sink>
  void flush(Sink& sink) {
    std::vector<trajectory> ending = std::move(live_);
    live_.clear();
    for (auto& t : ending) end_track(std::move(t), stop_reason::end_of_stream, sink);
  }

  template <class Sink>
  void advance(const rgbd_frame& next, const scene_flow_field& forward, const scene_flow_field* backward, Sink& sink) {
    const int max_steps = static_cast<int>(pruning_.max_steps());
    cell_grid cells(width_, height_, static_cast<int>(sampling_.stride()));
    near_.reset(width_, height_, separation());
    auto& near = near_;
    std::vector<trajectory> going;
    going.reserve(live_.size());
    for (auto& t : live_) {
      const std::optional<Eigen::Vector3d> d = motion_.displacement(forward, t.pixels.back());
      if (!d) {
        end_track(std::move(t), stop_reason::no_flow, sink);
        continue;
      }
      track_step s;
      s.previous = t.points.back();
      s.predicted = s.previous + *d;
      s.next = motion_.advance(s.previous, *d, next);
      const float u = s.next.pixel.x(), v = s.next.pixel.y();
      s.inside = u >= 0 && v >= 0 && u <= static_cast<float>(width_ - 1) && v <= static_cast<float>(height_ - 1);
      if (s.inside) {
        s.observed_depth_m = surface_depth(next.depth_m, u, v);
        if (backward) {
          if (const auto db = motion_.displacement(*backward, s.next.pixel)) s.fb_error_m = (*d + *db).norm();
        }
      }
      if (const stop_reason why = pruning_.check(s); why != stop_reason::none) {
        end_track(std::move(t), why, sink);
        continue;
      }
      t.points.push_back(s.next.point);
      t.pixels.push_back(s.next.pixel);
      if (max_steps > 0 && static_cast<int>(t.points.size()) - 1 >= max_steps) {
        end_track(std::move(t), stop_reason::complete, sink);
        continue;
      }
      if (crowded(cells, near, u, v)) {
        end_track(std::move(t), stop_reason::crowded, sink);
        continue;
      }
      going.push_back(std::move(t));
    }
    live_ = std::move(going);
  }

  double separation() const noexcept {
    return options_.min_separation_px > 0 ? options_.min_separation_px : 0.5 * static_cast<double>(sampling_.stride());
  }

  /// Buckets of side s over the image holding the pixels of the tracks kept so far this frame,
  /// so "is any kept track closer than s" looks at 3 x 3 buckets.
  struct neighbour_grid {
    double s = 1;
    int cols = 0, rows = 0;
    std::vector<int> head, next;
    std::vector<Eigen::Vector2f> where;
    void reset(int w, int h, double side) {
      s = side > 0 ? side : 1;
      cols = static_cast<int>(std::ceil(w / s)) + 1;
      rows = static_cast<int>(std::ceil(h / s)) + 1;
      head.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), -1);
      next.clear();
      where.clear();
    }
    int bucket(float c, int n) const noexcept { return std::clamp(static_cast<int>(c / s), 0, n - 1); }
    bool any_within(float u, float v) const noexcept {
      const int bi = bucket(u, cols), bj = bucket(v, rows);
      const double s2 = s * s;
      for (int j = std::max(0, bj - 1); j <= std::min(rows - 1, bj + 1); ++j)
        for (int i = std::max(0, bi - 1); i <= std::min(cols - 1, bi + 1); ++i)
          for (int k = head[static_cast<std::size_t>(j) * cols + i]; k >= 0; k = next[static_cast<std::size_t>(k)]) {
            const Eigen::Vector2f d = where[static_cast<std::size_t>(k)] - Eigen::Vector2f(u, v);
            if (static_cast<double>(d.squaredNorm()) < s2) return true;
          }
      return false;
    }
    void add(float u, float v) {
      const std::size_t b = static_cast<std::size_t>(bucket(v, rows)) * cols + bucket(u, cols);
      where.emplace_back(u, v);
      next.push_back(head[b]);
      head[b] = static_cast<int>(where.size()) - 1;
    }
  };

  /// Whether a track at (u, v) must give way to an older one already kept; records it otherwise.
  bool crowded(cell_grid& cells, neighbour_grid& near, float u, float v) const {
    switch (options_.rule) {
      case crowding::keep_all: break;
      case crowding::one_per_cell: {
        const std::ptrdiff_t c = cells.cell_of(u, v);
        if (c >= 0 && cells.count(c) > 0) return true;
        break;
      }
      case crowding::min_separation:
        if (near.any_within(u, v)) return true;
        near.add(u, v);
        break;
    }
    cells.mark(u, v);
    return false;
  }

  void seed(const rgbd_frame& frame) {
    cell_grid cells(width_, height_, static_cast<int>(sampling_.stride()));
    for (const auto& t : live_) cells.mark(t.pixels.back().x(), t.pixels.back().y());
    const std::vector<Eigen::Vector2f> seeds = sampling_.seed(frame, cells);
    live_.reserve(live_.size() + seeds.size());
    for (const auto& px : seeds) {
      const long x = std::lround(px.x()), y = std::lround(px.y());
      if (x < 0 || y < 0 || x >= width_ || y >= height_) continue;
      const double z = frame.depth_m(static_cast<int>(x), static_cast<int>(y));
      if (!(std::isfinite(z) && z > 0)) continue;
      trajectory t;
      t.id = next_id_++;
      t.start_frame = frame_;
      const std::size_t reserve = pruning_.max_steps() > 0 ? static_cast<std::size_t>(pruning_.max_steps()) + 1 : 16;
      t.points.reserve(reserve);
      t.pixels.reserve(reserve);
      t.points.push_back(frame.camera.back_project(px.x(), px.y(), z));
      t.pixels.push_back(px);
      live_.push_back(std::move(t));
      ++stats_.seeded;
    }
  }

  Sampling sampling_;
  Motion motion_;
  Pruning pruning_;
  dense_tracker_options options_;
  std::vector<trajectory> live_;
  std::int64_t next_id_ = 0;
  int frame_ = -1;
  int width_ = 0, height_ = 0;
  tracker_statistics stats_;
  neighbour_grid near_;
};

/// The batch form: `frames[0]` starts, then `frames[i]` is pushed with `forward[i - 1]` (the flow
/// from frame i-1 to i) and, when `backward` is not empty, `backward[i - 1]` (from i to i-1);
/// then `finish()`.  Returns every accepted trajectory, in the order a stream emits them
/// (`tracker` keeps its statistics).  Throws `invalid_argument` unless
/// forward.size() == frames.size() - 1 (or frames is empty) and backward is empty or of forward's size.
template <class Tracker>
std::vector<trajectory> track_sequence(Tracker& tracker, std::span<const rgbd_frame> frames,
                                       std::span<const scene_flow_field> forward,
                                       std::span<const scene_flow_field> backward = {}) {
  std::vector<trajectory> out;
  if (frames.empty()) return out;
  if (forward.size() + 1 != frames.size())
    throw invalid_argument("track_sequence: " + std::to_string(frames.size()) + " frames need " +
                           std::to_string(frames.size() - 1) + " flows, got " + std::to_string(forward.size()));
  if (!backward.empty() && backward.size() != forward.size())
    throw invalid_argument("track_sequence: backward flows must be as many as forward flows");
  auto sink = [&](trajectory&& t) { out.push_back(std::move(t)); };
  tracker.push(frames[0], sink);
  for (std::size_t i = 1; i < frames.size(); ++i)
    tracker.push(frames[i], forward[i - 1], backward.empty() ? nullptr : &backward[i - 1], sink);
  tracker.finish(sink);
  return out;
}

/// `track_sequence` with a default `dense_tracker<>`.
inline std::vector<trajectory> track_sequence(std::span<const rgbd_frame> frames,
                                              std::span<const scene_flow_field> forward,
                                              std::span<const scene_flow_field> backward = {}) {
  dense_tracker<> tracker;
  return track_sequence(tracker, frames, forward, backward);
}

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_DENSE_TRACKER_HPP
