// A bounded latest-wins mailbox between the link's I/O thread and the motion
// loop: when the reader falls behind, the oldest entries are overwritten (and
// counted), never queued without bound. Fixed storage, no allocation after
// construction.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include "tt/core/time.hpp"
#include "tt/link/delivered.hpp"

namespace tt::link {

class ObservationMailbox {
 public:
  explicit ObservationMailbox(std::size_t capacity);

  /// Stores one entry; overwrites the oldest when full. Never blocks for long.
  void push(const DeliveredObservation& item) noexcept;
  /// Pops the oldest entry, if any.
  bool tryPop(DeliveredObservation& out) noexcept;
  /// Pops the oldest entry, waiting up to `timeout` for one.
  bool waitPop(DeliveredObservation& out, Nanos timeout) noexcept;
  /// Pops up to out.size() entries, oldest first; returns how many.
  std::size_t drain(std::span<DeliveredObservation> out) noexcept;
  /// Wakes a waitPop() early (shutdown).
  void interrupt() noexcept;

  [[nodiscard]] std::size_t capacity() const noexcept { return slots_.size(); }
  [[nodiscard]] std::size_t size() const noexcept;
  [[nodiscard]] std::uint64_t pushed() const noexcept;
  /// Entries lost because the reader fell behind.
  [[nodiscard]] std::uint64_t overwritten() const noexcept;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<DeliveredObservation> slots_;
  std::size_t head_ = 0;  // oldest
  std::size_t count_ = 0;
  std::uint64_t pushed_ = 0;
  std::uint64_t overwritten_ = 0;
  bool interrupted_ = false;
};

}  // namespace tt::link
