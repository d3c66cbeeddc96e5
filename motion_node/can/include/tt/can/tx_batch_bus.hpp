// A Bus that collects what is sent until flush() and hands it to the bus
// beneath in one sendBatch: the drive emulator's seven TPDOs answering one
// SYNC become one sendmmsg instead of seven writes (under user-mode Linux
// each system call costs tens of microseconds). Receiving passes through.
// Not thread-safe: one thread sends and flushes.
#pragma once

#include <array>
#include <atomic>

#include "tt/can/bus.hpp"

namespace tt::can {

class TxBatchBus final : public Bus {
 public:
  /// Frames held before send() flushes on its own.
  static constexpr std::size_t kCapacity = 64;

  explicit TxBatchBus(Bus& inner) noexcept : inner_(inner) {}

  /// Queues the frame (flushing first when the queue is full). Invalid
  /// frames are refused at once; transmit failures come out of flush().
  std::error_code send(const Frame& frame) noexcept override;
  std::error_code receive(Frame& out, Nanos timeout) noexcept override {
    return inner_.receive(out, timeout);
  }
  std::error_code receiveBatch(std::span<Frame> out, Nanos timeout,
                               std::size_t& count) noexcept override {
    return inner_.receiveBatch(out, timeout, count);
  }
  /// The inner bus's counters; frames a failed flush dropped are counted as
  /// send errors there.
  [[nodiscard]] BusStats stats() const noexcept override { return inner_.stats(); }
  using Bus::receive;
  using Bus::send;

  /// Sends everything queued, in order. Returns the first failure; frames
  /// after it are dropped (and counted in dropped()).
  std::error_code flush() noexcept;
  [[nodiscard]] std::size_t queued() const noexcept { return queued_; }
  [[nodiscard]] std::uint64_t dropped() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }

 private:
  Bus& inner_;
  std::array<Frame, kCapacity> queue_{};
  std::size_t queued_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace tt::can
