#include "tt/wire/clock_sync.hpp"

#include <algorithm>

namespace tt::wire {

bool ClockOffsetEstimator::add(const ClockSyncSample& sample) noexcept {
  if (!plausible(sample)) {
    ++rejected_;
    return false;
  }
  window_[next_] = sample;
  next_ = (next_ + 1) % kWindow;
  count_ = std::min(count_ + 1, kWindow);
  ++accepted_;
  recompute();
  return true;
}

void ClockOffsetEstimator::reset() noexcept {
  next_ = 0;
  count_ = 0;
  offset_ = 0;
  best_rtt_ = 0;
}

void ClockOffsetEstimator::recompute() noexcept {
  // Sort indices by round trip (the window is small; no allocation).
  std::array<std::size_t, kWindow> order{};
  for (std::size_t i = 0; i < count_; ++i) order[i] = i;
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count_),
            [this](std::size_t a, std::size_t b) {
              return roundTripOf(window_[a]) < roundTripOf(window_[b]);
            });
  const std::size_t use = std::max<std::size_t>(1, count_ / 4);
  // 128-bit sum: hostile samples may hold offsets near the int64 limits; the
  // mean lies between them, so it fits again.
  __extension__ using Int128 = __int128;  // GCC/Clang extension; -Wpedantic-clean
  Int128 sum = 0;
  for (std::size_t i = 0; i < use; ++i) sum += offsetOf(window_[order[i]]);
  offset_ = static_cast<Nanos>(sum / static_cast<Int128>(use));
  best_rtt_ = roundTripOf(window_[order[0]]);
}

}  // namespace tt::wire
