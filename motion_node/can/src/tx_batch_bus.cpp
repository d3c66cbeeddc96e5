#include "tt/can/tx_batch_bus.hpp"

namespace tt::can {

std::error_code TxBatchBus::send(const Frame& frame) noexcept {
  if (!isValid(frame)) return BusErrc::invalid_frame;
  if (queued_ == queue_.size()) {
    if (const std::error_code ec = flush()) return ec;
  }
  queue_[queued_++] = frame;
  return {};
}

std::error_code TxBatchBus::flush() noexcept {
  if (queued_ == 0) return {};
  std::size_t sent = 0;
  const std::error_code ec = inner_.sendBatch({queue_.data(), queued_}, sent);
  if (sent < queued_) dropped_.fetch_add(queued_ - sent, std::memory_order_relaxed);
  queued_ = 0;
  return ec;
}

}  // namespace tt::can
