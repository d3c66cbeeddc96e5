// The bus interface every CAN user codes against: SocketCanBus for real
// hardware and vcan, SimBus endpoints for tests and the default demo.
// Every call is noexcept and reports through std::error_code (lely-core
// style), because the servo cycle must never throw.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <system_error>

#include "tt/can/frame.hpp"
#include "tt/core/time.hpp"

namespace tt::can {

/// Errors of the bus layer (category "tt.can"). OS errors (errno) come back in
/// std::system_category.
enum class BusErrc {
  timeout = 1,         // nothing received within the timeout
  tx_buffer_full,      // ENOBUFS: the transmit queue stayed full
  bus_off,             // controller is bus-off; frames are not sent
  error_frame,         // an error frame was received (the frame holds it)
  rx_overflow,         // frames were dropped because the receive queue was full
  invalid_frame,       // id, dlc or flags not sendable
  closed,              // the bus (or its medium) was closed
  interface_not_found  // no such CAN interface
};

}  // namespace tt::can

template <>
struct std::is_error_code_enum<tt::can::BusErrc> : std::true_type {};

namespace tt::can {

const std::error_category& busCategory() noexcept;
std::error_code make_error_code(BusErrc e) noexcept;

/// Counters every bus keeps; read them from any thread.
struct BusStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t tx_buffer_full = 0;  // ENOBUFS seen (even if a retry succeeded)
  std::uint64_t rx_dropped = 0;      // receive-queue overflow
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off_events = 0;
};

class Bus {
 public:
  virtual ~Bus() = default;

  /// Queues one frame for transmission. Returns {} on success.
  virtual std::error_code send(const Frame& frame) noexcept = 0;

  /// Waits up to `timeout` ns for one frame (0 = poll, negative = forever) and
  /// stores it, with its receive timestamp, in `out`. Returns BusErrc::timeout
  /// when nothing came; BusErrc::error_frame with `out` holding the error
  /// frame; other codes for failures.
  virtual std::error_code receive(Frame& out, Nanos timeout) noexcept = 0;

  [[nodiscard]] virtual BusStats stats() const noexcept = 0;

  /// Sends `frames` in order and stores in `sent` how many went out. Returns
  /// {} when all did, else the first failure (frames after it are not sent).
  /// SocketCanBus does it in one sendmmsg: where every system call is costly
  /// (user-mode Linux) a cycle's SYNC + 7 RPDOs cost one call, not eight.
  /// The default sends one by one.
  virtual std::error_code sendBatch(std::span<const Frame> frames, std::size_t& sent) noexcept;

  /// Waits up to `timeout` ns (0 = poll, negative = forever) for a first
  /// frame, then takes every frame already queued, up to out.size(); `count`
  /// says how many were stored. Error frames are stored too (Frame::error).
  /// Returns BusErrc::timeout when nothing came; BusErrc::bus_off or
  /// BusErrc::error_frame when the batch holds error frames (bus-off wins);
  /// another code for a failure (count frames may still be valid).
  /// SocketCanBus does it in at most one poll and one recvmmsg. The default
  /// calls receive() until it times out.
  virtual std::error_code receiveBatch(std::span<Frame> out, Nanos timeout,
                                       std::size_t& count) noexcept;

  /// Overloads with an out-parameter, for callers that prefer a bool.
  bool send(const Frame& frame, std::error_code& ec) noexcept {
    ec = send(frame);
    return !ec;
  }
  bool receive(Frame& out, Nanos timeout, std::error_code& ec) noexcept {
    ec = receive(out, timeout);
    return !ec;
  }
};

}  // namespace tt::can
