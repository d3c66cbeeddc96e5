// NTP-style clock offset estimation. The pinger stamps t1 (its clock), the
// answerer t2 and t3 (its clock), the pinger t4. With symmetric paths
//   offset = answerer_clock - pinger_clock = ((t2 - t1) + (t3 - t4)) / 2
//   round trip = (t4 - t1) - (t3 - t2)
// and the error of the offset is at most half the round trip, so the samples
// with the smallest round trip are the trustworthy ones.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "tt/core/time.hpp"

namespace tt::wire {

struct ClockSyncSample {
  Nanos t1 = 0;  ///< ping sent, pinger clock
  Nanos t2 = 0;  ///< ping received, answerer clock
  Nanos t3 = 0;  ///< pong sent, answerer clock
  Nanos t4 = 0;  ///< pong received, pinger clock
};

/// answerer clock minus pinger clock.
constexpr Nanos offsetOf(const ClockSyncSample& s) noexcept {
  return ((s.t2 - s.t1) + (s.t3 - s.t4)) / 2;
}
constexpr Nanos roundTripOf(const ClockSyncSample& s) noexcept {
  return (s.t4 - s.t1) - (s.t3 - s.t2);
}
/// A sample is usable when time did not run backwards on either side and no
/// difference overflows (the answerer's stamps come from the network).
constexpr bool plausible(const ClockSyncSample& s) noexcept {
  Nanos out = 0, back = 0, hold = 0, total = 0, rtt = 0, sum = 0;
  if (__builtin_sub_overflow(s.t2, s.t1, &out) || __builtin_sub_overflow(s.t3, s.t4, &back) ||
      __builtin_sub_overflow(s.t3, s.t2, &hold) || __builtin_sub_overflow(s.t4, s.t1, &total) ||
      __builtin_sub_overflow(total, hold, &rtt) || __builtin_add_overflow(out, back, &sum)) {
    return false;
  }
  return total >= 0 && hold >= 0 && rtt >= 0;
}

/// Converts a time of the answerer's clock into the pinger's: local = remote -
/// offset. False if that would overflow (hostile or corrupt input).
constexpr bool toLocalTime(Nanos remote, Nanos offset, Nanos& local) noexcept {
  return !__builtin_sub_overflow(remote, offset, &local);
}

/// Keeps the last kWindow samples; the estimate is the mean offset of the
/// quarter of them with the smallest round trips (the minimum alone is noisy
/// when timestamps jitter; the quarter still rejects the queued ones).
class ClockOffsetEstimator {
 public:
  static constexpr std::size_t kWindow = 32;

  /// Returns false (and ignores the sample) if it is not plausible().
  bool add(const ClockSyncSample& sample) noexcept;
  void reset() noexcept;

  [[nodiscard]] bool valid() const noexcept { return count_ > 0; }
  /// answerer minus pinger; 0 until valid().
  [[nodiscard]] Nanos offset() const noexcept { return offset_; }
  /// Smallest round trip in the window.
  [[nodiscard]] Nanos bestRoundTrip() const noexcept { return best_rtt_; }
  [[nodiscard]] std::size_t samples() const noexcept { return count_; }
  [[nodiscard]] std::uint64_t accepted() const noexcept { return accepted_; }
  [[nodiscard]] std::uint64_t rejected() const noexcept { return rejected_; }

 private:
  void recompute() noexcept;

  std::array<ClockSyncSample, kWindow> window_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  Nanos offset_ = 0;
  Nanos best_rtt_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace tt::wire
