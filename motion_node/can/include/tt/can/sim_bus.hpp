// An in-process CAN bus: any number of endpoints share one medium, every frame
// one endpoint sends reaches every other endpoint (not itself, as a SocketCAN
// socket does not receive its own frames), in one total order, stamped with
// the medium's clock. Thread-safe; sending and receiving never allocate
// (receive queues are preallocated rings; a full ring drops and counts).
//
//   tt::can::SimBus bus;
//   auto master = bus.connect("master");
//   auto drives = bus.connect("drives");
//   master->send(tt::can::Frame::make(0x080, {}));
//   drives->receive(frame, tt::fromMillis(1));
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tt/can/bus.hpp"
#include "tt/core/time.hpp"

namespace tt::can {

class SimBusEndpoint;

class SimBus {
 public:
  struct Options {
    std::size_t queue_capacity = 4096;  // frames each endpoint can buffer
    const Clock* clock = nullptr;       // stamps frames; nullptr = CLOCK_MONOTONIC
  };
  /// Called with every frame put on the medium, in bus order, from the
  /// sender's thread (e.g. a candump log writer). Must not block.
  using Tap = std::function<void(const Frame&)>;

  SimBus();
  explicit SimBus(Options options);
  ~SimBus();
  SimBus(const SimBus&) = delete;
  SimBus& operator=(const SimBus&) = delete;

  /// A new endpoint on this medium. It may outlive the SimBus object (it then
  /// reports BusErrc::closed).
  std::unique_ptr<SimBusEndpoint> connect(std::string name = {});
  /// Installs the tap (set-up time; replaces a previous one).
  void setTap(Tap tap);
  /// Frames every endpoint's blocking receive with BusErrc::closed.
  void close() noexcept;
  /// Frames carried so far.
  [[nodiscard]] std::uint64_t framesCarried() const noexcept;

  struct Medium;  // shared with endpoints

 private:
  std::shared_ptr<Medium> medium_;
};

class SimBusEndpoint final : public Bus {
 public:
  /// Handler for synchronous delivery: when set, frames for this endpoint are
  /// handed to it in the sender's thread instead of being queued (a
  /// deterministic single-threaded simulation). It may send on the bus.
  using Handler = std::function<void(const Frame&)>;

  ~SimBusEndpoint() override;
  std::error_code send(const Frame& frame) noexcept override;
  std::error_code receive(Frame& out, Nanos timeout) noexcept override;
  [[nodiscard]] BusStats stats() const noexcept override;
  using Bus::receive;
  using Bus::send;

  /// Set-up time only (not while frames flow).
  void setHandler(Handler handler);
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// Frames waiting in the receive queue.
  [[nodiscard]] std::size_t pending() const noexcept;

 private:
  friend class SimBus;
  friend struct SimBus::Medium;
  SimBusEndpoint(std::shared_ptr<SimBus::Medium> medium, std::string name, std::size_t capacity);
  void deliver(const Frame& frame) noexcept;  // called with the medium locked

  std::shared_ptr<SimBus::Medium> medium_;
  std::string name_;
  Handler handler_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<Frame> ring_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  bool closed_ = false;
  BusStats stats_;
};

}  // namespace tt::can
