#ifndef KINTRAJ_IO_VECTOR_FRAME_SOURCE_HPP
#define KINTRAJ_IO_VECTOR_FRAME_SOURCE_HPP

/// \file
/// `vector_frame_source`: frames held in memory, yielded in order (a `SizedFrameSource`).

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "kintraj/core/frame_source.hpp"
#include "kintraj/core/rgbd_frame.hpp"

namespace kintraj::io {

/// Yields copies of the frames it owns, first to last.  The caller is responsible
/// for the frame-source laws (same size and camera, non-decreasing timestamps);
/// kintraj/testing/frame_source_laws.hpp checks them.
class vector_frame_source {
 public:
  vector_frame_source() = default;
  explicit vector_frame_source(std::vector<rgbd_frame> frames) : frames_(std::move(frames)) {}

  /// The next frame (a copy), or nullopt after the last.
  std::optional<rgbd_frame> next() {
    if (cursor_ >= frames_.size()) return std::nullopt;
    return frames_[cursor_++];
  }
  /// All frames, however many were already yielded.
  std::size_t size() const noexcept { return frames_.size(); }
  /// Starts again from the first frame.
  void rewind() noexcept { cursor_ = 0; }
  const std::vector<rgbd_frame>& frames() const noexcept { return frames_; }

 private:
  std::vector<rgbd_frame> frames_;
  std::size_t cursor_ = 0;
};

static_assert(SizedFrameSource<vector_frame_source>);

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_VECTOR_FRAME_SOURCE_HPP
