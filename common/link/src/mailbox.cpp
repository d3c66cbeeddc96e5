#include "tt/link/mailbox.hpp"

#include <algorithm>
#include <chrono>

namespace tt::link {

ObservationMailbox::ObservationMailbox(std::size_t capacity)
    : slots_(std::max<std::size_t>(capacity, 1)) {}

void ObservationMailbox::push(const DeliveredObservation& item) noexcept {
  {
    std::lock_guard lock(mutex_);
    if (count_ == slots_.size()) {
      // Latest wins: the oldest entry is the least useful to a predictor.
      head_ = (head_ + 1) % slots_.size();
      --count_;
      ++overwritten_;
    }
    slots_[(head_ + count_) % slots_.size()] = item;
    ++count_;
    ++pushed_;
  }
  ready_.notify_one();
}

bool ObservationMailbox::tryPop(DeliveredObservation& out) noexcept {
  std::lock_guard lock(mutex_);
  if (count_ == 0) return false;
  out = slots_[head_];
  head_ = (head_ + 1) % slots_.size();
  --count_;
  return true;
}

bool ObservationMailbox::waitPop(DeliveredObservation& out, Nanos timeout) noexcept {
  std::unique_lock lock(mutex_);
  if (!ready_.wait_for(lock, std::chrono::nanoseconds(timeout),
                       [this] { return count_ > 0 || interrupted_; })) {
    return false;
  }
  if (count_ == 0) return false;
  out = slots_[head_];
  head_ = (head_ + 1) % slots_.size();
  --count_;
  return true;
}

std::size_t ObservationMailbox::drain(std::span<DeliveredObservation> out) noexcept {
  std::lock_guard lock(mutex_);
  const std::size_t n = std::min(out.size(), count_);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = slots_[head_];
    head_ = (head_ + 1) % slots_.size();
  }
  count_ -= n;
  return n;
}

void ObservationMailbox::interrupt() noexcept {
  {
    std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  ready_.notify_all();
}

std::size_t ObservationMailbox::size() const noexcept {
  std::lock_guard lock(mutex_);
  return count_;
}
std::uint64_t ObservationMailbox::pushed() const noexcept {
  std::lock_guard lock(mutex_);
  return pushed_;
}
std::uint64_t ObservationMailbox::overwritten() const noexcept {
  std::lock_guard lock(mutex_);
  return overwritten_;
}

}  // namespace tt::link
