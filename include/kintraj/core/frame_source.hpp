#ifndef KINTRAJ_CORE_FRAME_SOURCE_HPP
#define KINTRAJ_CORE_FRAME_SOURCE_HPP

/// \file
/// The frame-source concept family: anything that yields registered RGB-D frames
/// one at a time (a sequence on disk, a vector of frames, a synthetic renderer,
/// a live sensor).

#include <concepts>
#include <cstddef>
#include <optional>

#include "kintraj/core/rgbd_frame.hpp"

namespace kintraj {

/// A source of `rgbd_frame`s read one at a time: `s.next()` returns the next
/// frame, or `std::nullopt` once the source is exhausted.
///
/// Laws (checked by kintraj/testing/frame_source_laws.hpp):
///  - every frame satisfies `rgbd_frame::validate()`;
///  - all frames of one source have the same width, height and camera;
///  - timestamps are all NaN (unknown) or all finite and non-decreasing;
///  - exhaustion is final: after `next()` has returned `nullopt` it keeps doing so.
/// A source may be unbounded (a live sensor); callers decide when to stop.
template <class S>
concept FrameSource = requires(S& s) {
  { s.next() } -> std::same_as<std::optional<rgbd_frame>>;
};

/// A frame source that knows in advance how many frames it yields.
///
/// Extra law: a fresh source yields exactly `s.size()` frames before `nullopt`
/// (`size()` counts all frames, not the ones left).
template <class S>
concept SizedFrameSource = FrameSource<S> && requires(const S& s) {
  { s.size() } -> std::convertible_to<std::size_t>;
};

/// `s.size()` for a `SizedFrameSource`, else `nullopt` (the refinement is detected,
/// never required).
template <FrameSource S>
std::optional<std::size_t> known_size(const S& s) {
  if constexpr (SizedFrameSource<S>) return static_cast<std::size_t>(s.size());
  else return std::nullopt;
}

}  // namespace kintraj

#endif  // KINTRAJ_CORE_FRAME_SOURCE_HPP
