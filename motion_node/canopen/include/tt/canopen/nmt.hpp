// CiA 301 network management: NMT commands (master -> nodes), the SYNC
// producer's frame, and the NMT states heartbeats report.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "tt/can/frame.hpp"
#include "tt/canopen/cob.hpp"

namespace tt::canopen {

enum class NmtCommand : std::uint8_t {
  start = 0x01,
  stop = 0x02,
  enter_pre_operational = 0x80,
  reset_node = 0x81,
  reset_communication = 0x82,
};

/// NMT states as a heartbeat carries them (byte 0, bit 7 is the toggle of
/// node guarding and is ignored).
enum class NmtState : std::uint8_t {
  boot_up = 0x00,
  stopped = 0x04,
  operational = 0x05,
  pre_operational = 0x7F,
};

/// NMT command frame; node 0 addresses every node.
constexpr can::Frame nmtFrame(NmtCommand command, std::uint8_t node) noexcept {
  return can::Frame::make(cob::kNmt, {static_cast<std::uint8_t>(command), node});
}

/// SYNC without counter (DLC 0), the form every drive accepts.
constexpr can::Frame syncFrame() noexcept {
  return can::Frame::make(cob::kSync, {});
}

/// A heartbeat's (or boot-up's) state, or nullopt if the frame is not a valid
/// heartbeat (wrong DLC or unknown state).
constexpr std::optional<NmtState> parseHeartbeat(const can::Frame& f) noexcept {
  if (f.dlc != 1 || f.rtr) return std::nullopt;
  switch (f.data[0] & 0x7F) {
    case 0x00:
      return NmtState::boot_up;
    case 0x04:
      return NmtState::stopped;
    case 0x05:
      return NmtState::operational;
    case 0x7F:
      return NmtState::pre_operational;
    default:
      return std::nullopt;
  }
}

std::string_view toString(NmtState s) noexcept;

}  // namespace tt::canopen
