#pragma once
// Internal to rope::sim.
/// Counter-based random numbers: a value is a pure function of its key, so results do not depend
/// on the order in which threads draw them, and the bytes are the same on every machine.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace rope::sim::detail {

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Key of one lidar ray.
inline std::uint64_t rayKey(std::uint64_t seed, std::uint64_t sweep, int column, int beam) {
  std::uint64_t k = mix64(seed);
  k = mix64(k ^ sweep);
  return mix64(k ^ ((static_cast<std::uint64_t>(static_cast<std::uint32_t>(column)) << 32) |
                    static_cast<std::uint32_t>(beam)));
}

/// Uniform in [0, 1) from stream `stream` of `key`.
inline double uniform01(std::uint64_t key, std::uint64_t stream) {
  return static_cast<double>(mix64(key + 0xD1B54A32D192ED03ull * (stream + 1)) >> 11) * 0x1.0p-53;
}

/// Standard normal from streams (2 stream, 2 stream + 1) of `key` (Box-Muller).
inline double gaussian(std::uint64_t key, std::uint64_t stream) {
  const double u1 = 1.0 - uniform01(key, 2 * stream);
  const double u2 = uniform01(key, 2 * stream + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace rope::sim::detail
