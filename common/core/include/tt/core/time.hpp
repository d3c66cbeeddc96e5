// Time as int64 nanoseconds, and a clock interface so tests and replays can
// inject time. Every host stamps with its own monotonic clock.
#pragma once

#include <atomic>
#include <cstdint>

namespace tt {

/// Nanoseconds, on some clock; the clock is named by the variable.
using Nanos = std::int64_t;

constexpr Nanos kNanosPerSecond = 1'000'000'000;
constexpr Nanos kNanosPerMilli = 1'000'000;
constexpr Nanos kNanosPerMicro = 1'000;

constexpr double toSeconds(Nanos t) noexcept {
  return static_cast<double>(t) * 1e-9;
}
constexpr Nanos fromSeconds(double s) noexcept {
  return static_cast<Nanos>(s * 1e9);
}
constexpr Nanos fromMillis(double ms) noexcept {
  return static_cast<Nanos>(ms * 1e6);
}
constexpr Nanos fromMicros(double us) noexcept {
  return static_cast<Nanos>(us * 1e3);
}

/// CLOCK_MONOTONIC now, in nanoseconds. Never jumps; not comparable across hosts.
Nanos monotonicNow() noexcept;

/// Sleep until an absolute CLOCK_MONOTONIC time (clock_nanosleep TIMER_ABSTIME);
/// retries on EINTR.
void sleepUntil(Nanos deadline) noexcept;

/// A source of time. Production code takes a Clock& so tests can drive it.
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual Nanos now() const noexcept = 0;
};

/// The host's monotonic clock.
class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] Nanos now() const noexcept override { return monotonicNow(); }
};

/// The monotonic clock shifted by a fixed offset: models another host's clock
/// in tests (the link must estimate this offset).
class OffsetClock final : public Clock {
 public:
  explicit OffsetClock(Nanos offset) noexcept : offset_(offset) {}
  [[nodiscard]] Nanos now() const noexcept override { return monotonicNow() + offset_; }

 private:
  Nanos offset_;
};

/// A clock that only moves when told to; thread-safe.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(Nanos start = 0) noexcept : now_(start) {}
  [[nodiscard]] Nanos now() const noexcept override { return now_.load(std::memory_order_acquire); }
  void set(Nanos t) noexcept { now_.store(t, std::memory_order_release); }
  void advance(Nanos dt) noexcept { now_.fetch_add(dt, std::memory_order_acq_rel); }

 private:
  std::atomic<Nanos> now_;
};

}  // namespace tt
