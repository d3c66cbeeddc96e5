// Per-cycle statistics of the servo loop, recorded without allocation into
// preallocated rings; percentiles are computed off the cycle.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "tt/core/time.hpp"

namespace tt::servo {

// Statistics are written by the servo thread only and read by any thread
// at any time (motion_node's periodic report): every value is a relaxed
// atomic, so a reader sees whole values, never a torn one, at the cost of
// a plain store on the writer's side. A reader's set of values is not one
// instant's (statistics need not be).

/// A counter with one writer and any number of readers.
class RelaxedCounter {
 public:
  RelaxedCounter() = default;
  RelaxedCounter(const RelaxedCounter& other) noexcept : value_(other.load()) {}
  RelaxedCounter& operator=(const RelaxedCounter& other) noexcept {
    value_.store(other.load(), std::memory_order_relaxed);
    return *this;
  }
  /// The single writer's increment: a load and a store, no locked RMW.
  RelaxedCounter& operator+=(std::uint64_t n) noexcept {
    value_.store(value_.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
    return *this;
  }
  RelaxedCounter& operator++() noexcept { return *this += 1; }
  [[nodiscard]] std::uint64_t load() const noexcept {
    return value_.load(std::memory_order_relaxed);
  }
  // Implicit, so readers keep writing `counters.cycles` as for a plain integer.
  operator std::uint64_t() const noexcept { return load(); }  // NOLINT(google-explicit-constructor)

 private:
  std::atomic<std::uint64_t> value_{0};
};

/// A ring of the last `capacity` samples (ns) of one quantity.
class SampleRing {
 public:
  explicit SampleRing(std::size_t capacity = 0)
      : samples_(std::make_unique<std::atomic<Nanos>[]>(capacity)), capacity_(capacity) {}
  // Not movable: its atomics are not (the defaulted moves were deleted anyway).
  SampleRing(SampleRing&&) = delete;
  SampleRing& operator=(SampleRing&&) = delete;

  /// Servo thread only.
  void add(Nanos v) noexcept {
    if (capacity_ == 0) return;
    const std::size_t next = next_.load(std::memory_order_relaxed);
    samples_[next].store(v, std::memory_order_relaxed);
    next_.store(next + 1 == capacity_ ? 0 : next + 1, std::memory_order_relaxed);
    const std::size_t count = count_.load(std::memory_order_relaxed);
    // Release: a reader that sees the new count sees the sample it covers.
    if (count < capacity_) count_.store(count + 1, std::memory_order_release);
  }
  [[nodiscard]] std::size_t size() const noexcept { return count_.load(std::memory_order_acquire); }

  struct Summary {
    std::size_t count = 0;
    Nanos p50 = 0, p99 = 0, max = 0, min = 0;
    double mean = 0;
  };
  /// Any thread, off the cycle (copies and sorts).
  [[nodiscard]] Summary summary() const;

 private:
  std::unique_ptr<std::atomic<Nanos>[]> samples_;
  std::size_t capacity_ = 0;
  std::atomic<std::size_t> next_{0};
  std::atomic<std::size_t> count_{0};
};

struct CycleCounters {
  RelaxedCounter cycles;
  RelaxedCounter missed_tpdos;  // TPDOs not there by the wait deadline
  RelaxedCounter late_tpdos;    // TPDOs that arrived after their cycle
  RelaxedCounter overruns;      // cycles started more than one period late
  RelaxedCounter send_errors;
  RelaxedCounter bus_errors;  // error frames and receive errors
  RelaxedCounter unexpected_frames;
};

struct CycleStats {
  explicit CycleStats(std::size_t capacity = 1 << 16)
      : period(capacity), wake_latency(capacity), compute(capacity) {}
  SampleRing period;        // time between cycle starts
  SampleRing wake_latency;  // cycle start minus its deadline
  SampleRing compute;       // cycle work without the TPDO wait
  CycleCounters counters;
};

}  // namespace tt::servo
