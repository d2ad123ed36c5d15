#ifndef KINTRAJ_TESTING_FRAME_SOURCE_LAWS_HPP
#define KINTRAJ_TESTING_FRAME_SOURCE_LAWS_HPP

/// \file
/// Checks the laws of `kintraj::FrameSource` (kintraj/core/frame_source.hpp) on a
/// user's source, without any test framework: the report lists every violation.

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/frame_source.hpp"
#include "kintraj/core/rgbd_frame.hpp"

namespace kintraj::testing {

/// What `check_frame_source_laws` found.
struct frame_source_law_report {
  std::size_t frames = 0;       ///< frames drawn from the source
  bool exhausted = false;       ///< the source returned nullopt before `max_frames`
  std::vector<std::string> violations;

  bool ok() const noexcept { return violations.empty(); }
  /// All violations, one per line ("" when ok).
  std::string message() const {
    std::string s;
    for (const auto& v : violations) s += v + "\n";
    return s;
  }
};

/// Drains a fresh `source` (at most `max_frames` frames, so unbounded sources
/// terminate) and checks: each frame validates; all share the first frame's size
/// and camera; timestamps are all NaN or all finite and non-decreasing; once
/// exhausted, `next()` stays nullopt (asked twice more); for a `SizedFrameSource`,
/// the number of frames equals `size()` read before the first `next()`.
template <kintraj::FrameSource S>
frame_source_law_report check_frame_source_laws(S& source, std::size_t max_frames = 100000) {
  frame_source_law_report r;
  const std::optional<std::size_t> announced = kintraj::known_size(source);
  std::optional<rgbd_frame> first;
  double last_t = 0;
  auto fail = [&](std::size_t i, const std::string& what) {
    r.violations.push_back("frame " + std::to_string(i) + ": " + what);
  };
  while (r.frames < max_frames) {
    std::optional<rgbd_frame> f = source.next();
    if (!f) {
      r.exhausted = true;
      break;
    }
    const std::size_t i = r.frames++;
    try {
      f->validate();
    } catch (const error& e) {
      fail(i, std::string("invalid frame: ") + e.what());
    }
    if (!first) {
      if (!std::isnan(f->timestamp_s) && !std::isfinite(f->timestamp_s)) fail(i, "timestamp is not finite");
      last_t = f->timestamp_s;
      first = std::move(f);
      continue;
    }
    if (f->width() != first->width() || f->height() != first->height())
      fail(i, "size " + std::to_string(f->width()) + "x" + std::to_string(f->height()) + " differs from the first frame's " +
                  std::to_string(first->width()) + "x" + std::to_string(first->height()));
    if (!(f->camera == first->camera)) fail(i, "camera differs from the first frame's");
    const double t = f->timestamp_s;
    if (std::isnan(t) != std::isnan(first->timestamp_s))
      fail(i, "timestamps must be all NaN or all known");
    else if (!std::isnan(t) && !(std::isfinite(t) && t >= last_t))
      fail(i, "timestamp " + std::to_string(t) + " s is not finite or precedes the previous " + std::to_string(last_t) + " s");
    if (!std::isnan(t)) last_t = t;
  }
  if (r.exhausted) {
    for (int k = 0; k < 2; ++k)
      if (source.next()) {
        r.violations.push_back("next() yielded a frame after returning nullopt");
        break;
      }
    if (announced && *announced != r.frames)
      r.violations.push_back("size() announced " + std::to_string(*announced) + " frames but the source yielded " +
                             std::to_string(r.frames));
  }
  return r;
}

}  // namespace kintraj::testing

#endif  // KINTRAJ_TESTING_FRAME_SOURCE_LAWS_HPP
