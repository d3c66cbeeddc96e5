// SplitMix64 (Steele, Lea and Flood 2014): a tiny generator whose output is
// fixed by its definition, so a seed gives the same serves, noise and
// simulated observations with every compiler and standard library (the
// <random> distributions are not specified bit for bit).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tt {

/// The SplitMix64 output function: a 64-bit mix in which neighbouring inputs
/// give unrelated outputs (also usable as a hash of a seed and an index).
constexpr std::uint64_t splitMix64Mix(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

class SplitMix64 {
 public:
  static constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ULL;

  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}

  constexpr std::uint64_t next() noexcept { return splitMix64Mix(state_ += kGamma); }
  /// Uniform in [0, 1), the top 53 bits.
  constexpr double uniform() noexcept { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  constexpr double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, the cosine branch: two draws per sample).
  double gaussian() noexcept {
    const double u1 = std::max(uniform(), 1e-300);
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace tt
