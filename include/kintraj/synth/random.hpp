#ifndef KINTRAJ_SYNTH_RANDOM_HPP
#define KINTRAJ_SYNTH_RANDOM_HPP

/// \file
/// Counter-based random numbers for the renderer: every per-pixel draw is a pure
/// function of (seed, frame, pixel, stream), so a rendered frame is identical
/// whatever the number of threads or the order in which frames are rendered.
/// Sequential draws (people, repetitions) use `std::mt19937_64` seeded by `mix`.

#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace kintraj::synth {

/// The SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijection on 64-bit words
/// whose output bits each depend on every input bit (full avalanche).
constexpr std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A 64-bit key from a list of words, order-sensitive: mix({a, b}) != mix({b, a}) in general.
constexpr std::uint64_t mix(std::initializer_list<std::uint64_t> words) noexcept {
  std::uint64_t h = 0x243F6A8885A308D3ull;
  for (const std::uint64_t w : words) h = splitmix64(h ^ splitmix64(w));
  return h;
}

/// The key of draw `i` of a stream: stream + i * gamma (gamma = 2^64 / golden ratio),
/// so that hashing it with `splitmix64` is exactly the SplitMix64 generator's i-th
/// output: one hash per draw, independent of the order of draws.
constexpr std::uint64_t counter_key(std::uint64_t stream, std::uint64_t i) noexcept {
  return stream + i * 0x9E3779B97F4A7C15ull;
}

/// A uniform number in [0, 1) from the top 53 bits of `key`'s hash.
constexpr double uniform01(std::uint64_t key) noexcept {
  return static_cast<double>(splitmix64(key) >> 11) * (1.0 / 9007199254740992.0);
}

/// An approximately standard normal number from one hash: the Irwin-Hall sum of
/// four independent 16-bit uniforms, centred and scaled to unit variance,
///   g = sqrt(3) (U1 + U2 + U3 + U4 - 2),   E g = 0, Var g = 1, |g| <= 2 sqrt(3).
/// Mean and variance are exact; the tails stop at 3.46 sigma (documented in docs/synth.md).
constexpr double gaussian_approx(std::uint64_t key) noexcept {
  const std::uint64_t h = splitmix64(key);
  constexpr double inv = 1.0 / 65536.0;
  const double s = (static_cast<double>(h & 0xFFFF) + 0.5) * inv + (static_cast<double>((h >> 16) & 0xFFFF) + 0.5) * inv +
                   (static_cast<double>((h >> 32) & 0xFFFF) + 0.5) * inv + (static_cast<double>(h >> 48) + 0.5) * inv;
  return 1.7320508075688772 * (s - 2.0);
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_RANDOM_HPP
