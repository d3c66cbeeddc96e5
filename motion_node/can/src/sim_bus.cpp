#include "tt/can/sim_bus.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>

namespace tt::can {

struct SimBus::Medium {
  // Recursive so a synchronous handler may send from inside a delivery.
  std::recursive_mutex mutex;
  std::vector<SimBusEndpoint*> endpoints;
  Tap tap;
  const Clock* clock = nullptr;
  std::size_t capacity = 0;
  bool closed = false;
  std::atomic<std::uint64_t> carried{0};
};

SimBus::SimBus() : SimBus(Options{}) {}

SimBus::SimBus(Options options) : medium_(std::make_shared<Medium>()) {
  medium_->clock = options.clock;
  medium_->capacity = std::max<std::size_t>(options.queue_capacity, 1);
}

SimBus::~SimBus() {
  close();
}

std::unique_ptr<SimBusEndpoint> SimBus::connect(std::string name) {
  std::unique_ptr<SimBusEndpoint> endpoint(
      new SimBusEndpoint(medium_, std::move(name), medium_->capacity));
  std::lock_guard lock(medium_->mutex);
  medium_->endpoints.push_back(endpoint.get());
  return endpoint;
}

void SimBus::setTap(Tap tap) {
  std::lock_guard lock(medium_->mutex);
  medium_->tap = std::move(tap);
}

void SimBus::close() noexcept {
  std::lock_guard lock(medium_->mutex);
  medium_->closed = true;
  for (SimBusEndpoint* e : medium_->endpoints) {
    std::lock_guard elock(e->mutex_);
    e->closed_ = true;
    e->ready_.notify_all();
  }
}

std::uint64_t SimBus::framesCarried() const noexcept {
  return medium_->carried.load(std::memory_order_relaxed);
}

SimBusEndpoint::SimBusEndpoint(std::shared_ptr<SimBus::Medium> medium, std::string name,
                               std::size_t capacity)
    : medium_(std::move(medium)), name_(std::move(name)), ring_(capacity) {}

SimBusEndpoint::~SimBusEndpoint() {
  std::lock_guard lock(medium_->mutex);
  auto& list = medium_->endpoints;
  list.erase(std::remove(list.begin(), list.end(), this), list.end());
}

void SimBusEndpoint::setHandler(Handler handler) {
  std::lock_guard lock(medium_->mutex);
  handler_ = std::move(handler);
}

std::error_code SimBusEndpoint::send(const Frame& frame) noexcept {
  if (!isValid(frame)) {
    std::lock_guard lock(mutex_);
    ++stats_.send_errors;
    return BusErrc::invalid_frame;
  }
  std::lock_guard lock(medium_->mutex);
  if (medium_->closed) return BusErrc::closed;
  Frame stamped = frame;
  stamped.timestamp = medium_->clock ? medium_->clock->now() : monotonicNow();
  medium_->carried.fetch_add(1, std::memory_order_relaxed);
  {
    std::lock_guard elock(mutex_);
    ++stats_.frames_sent;
  }
  if (medium_->tap) medium_->tap(stamped);
  // Index loop: a handler may connect nothing, but it may send, which re-enters
  // this function and walks the same (unchanged) list.
  for (std::size_t i = 0; i < medium_->endpoints.size(); ++i) {
    SimBusEndpoint* e = medium_->endpoints[i];
    if (e != this) e->deliver(stamped);
  }
  return {};
}

void SimBusEndpoint::deliver(const Frame& frame) noexcept {
  if (handler_) {
    {
      std::lock_guard lock(mutex_);
      ++stats_.frames_received;
    }
    handler_(frame);
    return;
  }
  std::lock_guard lock(mutex_);
  if (count_ == ring_.size()) {
    ++stats_.rx_dropped;
    return;
  }
  ring_[(head_ + count_) % ring_.size()] = frame;
  ++count_;
  ready_.notify_one();
}

std::error_code SimBusEndpoint::receive(Frame& out, Nanos timeout) noexcept {
  std::unique_lock lock(mutex_);
  auto has_frame = [this] { return count_ > 0 || closed_; };
  if (!has_frame()) {
    if (timeout == 0) return BusErrc::timeout;
    if (timeout < 0) {
      ready_.wait(lock, has_frame);
    } else if (!ready_.wait_for(lock, std::chrono::nanoseconds(timeout), has_frame)) {
      return BusErrc::timeout;
    }
  }
  if (count_ == 0) return BusErrc::closed;
  out = ring_[head_];
  head_ = (head_ + 1) % ring_.size();
  --count_;
  ++stats_.frames_received;
  return {};
}

BusStats SimBusEndpoint::stats() const noexcept {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::size_t SimBusEndpoint::pending() const noexcept {
  std::lock_guard lock(mutex_);
  return count_;
}

}  // namespace tt::can
