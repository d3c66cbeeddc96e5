// Per-cycle statistics of the servo loop, recorded without allocation into
// preallocated rings; percentiles are computed off the cycle.
#pragma once

#include <cstdint>
#include <vector>

#include "tt/core/time.hpp"

namespace tt::servo {

/// A ring of the last `capacity` samples (ns) of one quantity.
class SampleRing {
 public:
  explicit SampleRing(std::size_t capacity = 0) : samples_(capacity) {}
  void add(Nanos v) noexcept {
    if (samples_.empty()) return;
    samples_[next_] = v;
    next_ = (next_ + 1) % samples_.size();
    if (count_ < samples_.size()) ++count_;
  }
  [[nodiscard]] std::size_t size() const noexcept { return count_; }

  struct Summary {
    std::size_t count = 0;
    Nanos p50 = 0, p99 = 0, max = 0, min = 0;
    double mean = 0;
  };
  /// Off the cycle (copies and sorts).
  [[nodiscard]] Summary summary() const;

 private:
  std::vector<Nanos> samples_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

struct CycleCounters {
  std::uint64_t cycles = 0;
  std::uint64_t missed_tpdos = 0;  // TPDOs not there by the wait deadline
  std::uint64_t late_tpdos = 0;    // TPDOs that arrived after their cycle
  std::uint64_t overruns = 0;      // cycles started more than one period late
  std::uint64_t send_errors = 0;
  std::uint64_t bus_errors = 0;  // error frames and receive errors
  std::uint64_t unexpected_frames = 0;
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
