#ifndef KINTRAJ_DETAIL_HASH_HPP
#define KINTRAJ_DETAIL_HASH_HPP

/// \file
/// FNV-1a, 64 bits (Fowler, Noll, Vo): the one content hash of cache keys, model
/// fingerprints and cache checksums.  Not cryptographic: it tells changed inputs apart,
/// it does not resist someone who crafts collisions.

#include <cstddef>
#include <cstdint>

namespace kintraj::detail {

/// The FNV-1a 64 offset basis: the hash of no bytes.
inline constexpr std::uint64_t fnv1a_offset = 14695981039346656037ull;
/// The FNV-1a 64 prime.
inline constexpr std::uint64_t fnv1a_prime = 1099511628211ull;

/// FNV-1a 64 of the `n` bytes at `p`, continuing from `h` (so hashing a then b equals
/// hashing their concatenation): h = (h xor byte) * prime for every byte in order.
inline std::uint64_t fnv1a(const void* p, std::size_t n, std::uint64_t h = fnv1a_offset) noexcept {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * fnv1a_prime;
  return h;
}

}  // namespace kintraj::detail

#endif  // KINTRAJ_DETAIL_HASH_HPP
