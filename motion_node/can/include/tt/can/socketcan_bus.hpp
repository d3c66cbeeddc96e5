// A Linux SocketCAN raw socket (real controllers and vcan). Receives the
// controller's error frames (bus-off, error passive, lost arbitration ...),
// stamps every frame with the kernel's receive time (SO_TIMESTAMP), and
// handles a full transmit queue (ENOBUFS) by waiting briefly for room once
// before reporting BusErrc::tx_buffer_full. The socket does not receive its
// own frames. Batches go through sendmmsg / recvmmsg and the receive stamps
// need no clock read per frame: under user-mode Linux every system call costs
// tens of microseconds (docs/can.md), so the servo cycle makes as few as it
// can.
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
  /// Stamp received frames with CLOCK_REALTIME (the kernel's SO_TIMESTAMP
  /// as candump prints it) instead of CLOCK_MONOTONIC: for bus recorders.
  bool realtime_timestamps = false;
  /// Receive buffer size in bytes (0 = the system default). A recorder that
  /// reads in bursts needs room for every frame in between; as root the
  /// limit net.core.rmem_max is overridden (SO_RCVBUFFORCE).
  int receive_buffer_bytes = 0;
  /// The longest wait of receiveBlocking() (SO_RCVTIMEO; 0 = forever). The
  /// kernel keeps it in jiffies: it is rounded up to the guest's tick (10 ms
  /// at HZ=100), so it suits a periodic housekeeping wake-up, not a deadline.
  Nanos receive_timeout = 0;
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
  std::error_code sendBatch(std::span<const Frame> frames, std::size_t& sent) noexcept override;
  std::error_code receiveBatch(std::span<Frame> out, Nanos timeout,
                               std::size_t& count) noexcept override;
  /// receiveBatch() in a single system call: a blocking recvmmsg that
  /// returns once a frame came (with every frame already queued) or after
  /// options.receive_timeout (BusErrc::timeout).
  std::error_code receiveBlocking(std::span<Frame> out, std::size_t& count) noexcept;
  [[nodiscard]] BusStats stats() const noexcept override;
  using Bus::receive;
  using Bus::send;

  /// The socket's receive buffer as the kernel granted it (bytes; 0 when closed).
  [[nodiscard]] int receiveBufferBytes() const noexcept;

  [[nodiscard]] ControllerState controllerState() const noexcept {
    return state_.load(std::memory_order_relaxed);
  }

 private:
  void noteErrorFrame(const Frame& f) noexcept;
  /// Waits until the socket is readable or `timeout` passed (0: no wait).
  std::error_code waitReadable(Nanos timeout) noexcept;
  /// One recvmmsg with `flags` into `out`, decoded.
  std::error_code receiveInto(std::span<Frame> out, int flags, std::size_t& count) noexcept;
  /// Converts one received raw frame (with its control messages) into `out`.
  std::error_code decode(const void* raw, std::size_t length, void* header, Frame& out) noexcept;
  /// Realtime minus monotonic, refreshed every kOffsetRefresh batches so a
  /// receive costs no clock read per frame (clock steps show up late by at
  /// most that many batches).
  Nanos realtimeOffset() noexcept;
  static constexpr std::uint32_t kOffsetRefresh = 256;

  int fd_ = -1;
  Nanos realtime_offset_ = 0;
  std::uint32_t batches_since_offset_ = kOffsetRefresh;
  std::uint32_t last_drop_count_ = 0;
  SocketCanOptions options_;
  std::atomic<ControllerState> state_{ControllerState::active};
  struct Counters {
    std::atomic<std::uint64_t> sent{0}, received{0}, send_errors{0}, enobufs{0}, dropped{0},
        error_frames{0}, bus_off{0};
  } counters_;
};

}  // namespace tt::can
