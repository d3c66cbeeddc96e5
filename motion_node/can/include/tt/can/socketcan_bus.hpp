// A Linux SocketCAN raw socket (real controllers and vcan). Receives the
// controller's error frames (bus-off, error passive, lost arbitration ...),
// stamps every frame with the kernel's receive time (SO_TIMESTAMP), and
// handles a full transmit queue (ENOBUFS) by waiting briefly for room once
// before reporting BusErrc::tx_buffer_full. The socket does not receive its
// own frames.
#pragma once

#include <atomic>
#include <string>

#include "tt/can/bus.hpp"

namespace tt::can {

struct SocketCanOptions {
  std::string interface = "vcan0";
  /// How long send() waits for transmit-queue room after ENOBUFS.
  Nanos enobufs_wait = 500 * kNanosPerMicro;
  /// Receive error frames (recommended; they reveal bus-off).
  bool error_frames = true;
};

/// Controller state as the error frames report it.
enum class ControllerState { active, warning, passive, bus_off };

class SocketCanBus final : public Bus {
 public:
  /// A closed bus; open() binds it to an interface.
  SocketCanBus() = default;
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  /// Opens a raw CAN socket on `options.interface`. Errors: interface_not_found,
  /// or the OS error (e.g. EAFNOSUPPORT on a kernel without CAN).
  std::error_code open(const SocketCanOptions& options) noexcept;
  void close() noexcept;
  [[nodiscard]] bool isOpen() const noexcept { return fd_ >= 0; }

  std::error_code send(const Frame& frame) noexcept override;
  std::error_code receive(Frame& out, Nanos timeout) noexcept override;
  [[nodiscard]] BusStats stats() const noexcept override;
  using Bus::receive;
  using Bus::send;

  [[nodiscard]] ControllerState controllerState() const noexcept {
    return state_.load(std::memory_order_relaxed);
  }

 private:
  void noteErrorFrame(const Frame& f) noexcept;

  int fd_ = -1;
  SocketCanOptions options_;
  std::atomic<ControllerState> state_{ControllerState::active};
  struct Counters {
    std::atomic<std::uint64_t> sent{0}, received{0}, send_errors{0}, enobufs{0}, dropped{0},
        error_frames{0}, bus_off{0};
  } counters_;
};

}  // namespace tt::can
