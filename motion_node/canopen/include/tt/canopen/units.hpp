// Joint angle <-> drive position counts. The encoder sits on the motor shaft,
// before the gear: counts = sign * angle / 2pi * gear_ratio * counts_per_rev
// + zero_offset_counts.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace tt::canopen {

struct JointScale {
  double gear_ratio = 1.0;            // motor turns per joint turn
  double counts_per_motor_rev = 1.0;  // encoder counts per motor turn (after quadrature)
  int direction = 1;                  // +1 or -1: drive's positive sense vs the joint's
  std::int32_t zero_offset_counts = 0;

  [[nodiscard]] constexpr double countsPerRadian() const noexcept {
    return direction * gear_ratio * counts_per_motor_rev / (2.0 * std::numbers::pi);
  }
  /// Nearest count, saturated to the int32 range (a wild reference must not
  /// wrap around to the other end of the range).
  [[nodiscard]] std::int32_t toCounts(double radians) const noexcept {
    const double c = std::nearbyint(radians * countsPerRadian()) + zero_offset_counts;
    constexpr double kLo = std::numeric_limits<std::int32_t>::min();
    constexpr double kHi = std::numeric_limits<std::int32_t>::max();
    if (!(c >= kLo)) return std::numeric_limits<std::int32_t>::min();  // also NaN
    if (c > kHi) return std::numeric_limits<std::int32_t>::max();
    return static_cast<std::int32_t>(c);
  }
  [[nodiscard]] constexpr double toRadians(std::int32_t counts) const noexcept {
    return (static_cast<double>(counts) - zero_offset_counts) / countsPerRadian();
  }
  /// One count in radians: the quantisation of every position we read.
  [[nodiscard]] constexpr double resolution() const noexcept {
    const double c = countsPerRadian();
    return 1.0 / (c < 0 ? -c : c);
  }
};

}  // namespace tt::canopen
