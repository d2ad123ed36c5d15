#ifndef KINTRAJ_IO_INPUT_LIMITS_HPP
#define KINTRAJ_IO_INPUT_LIMITS_HPP

/// \file
/// Bounded memory for any input: the readers of images (`read_image_file`) and flow fields
/// (`read_pfm`, `read_flo`) take the size a file's header announces and refuse it, before
/// decoding or allocating, when it exceeds a limit in pixels (a parameter of each reader,
/// `default_max_pixels` unless given).  So a few-KB "decompression bomb" (a PNG whose IHDR
/// announces 100000 x 100000) costs nothing.  The largest allocation of a reader is then
/// bounded by about max_pixels x bytes per pixel (8192 x 8192 x 4 channels x 2 bytes = 512 MiB
/// for an image, x 12 bytes = 768 MiB for a PFM scene flow).

#include <filesystem>
#include <string>

#include "kintraj/core/error.hpp"

namespace kintraj::io {

/// The default limit: 8192 x 8192 pixels (67,108,864), above every RGB-D camera and the
/// Middlebury / TUM data kintraj uses (at most 2 Mpx).
inline constexpr long long default_max_pixels = 8192LL * 8192LL;

/// Throws `file_error` naming `path` unless the `what` header's `width` x `height` is at
/// least 1 x 1 and at most `max_pixels` pixels.  Overflow-free for any 64-bit sizes.
inline void check_announced_size(const std::filesystem::path& path, const std::string& what, long long width,
                                 long long height, long long max_pixels) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width <= 0 || height <= 0) throw file_error(path, what + " header announces an empty size (" + size + ")");
  if (width > max_pixels / height)
    throw file_error(path, what + " header announces " + size + " pixels, more than the limit of " +
                               std::to_string(max_pixels) + " pixels; refused before decoding");
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_INPUT_LIMITS_HPP
