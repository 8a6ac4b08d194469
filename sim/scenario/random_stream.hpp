#pragma once
/// Random streams of a run: one 64-bit engine per consumer, seeded from the scenario seed and the
/// consumer's own key, with draws computed here rather than by std:: distributions (whose
/// algorithms differ between standard libraries), so a seed gives the same numbers everywhere.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace twistbench {

/// The seed of stream `key` of a run seeded with `seed` (splitmix64 of both).
inline std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t key) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (key + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Uniform in [0, 1) from 53 random bits.
inline double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Standard normal (Box-Muller on two uniforms).
inline double StandardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// Stream keys of the simulated sensors, apart from any disturbance entry's key.
inline constexpr std::uint64_t kGyroNoiseStream = 0x67796E6F697365ull;  // "gynoise"

}  // namespace twistbench
