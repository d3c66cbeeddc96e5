// One classic CAN 2.0 frame (up to 8 data bytes) as every bus of ours carries
// it. Plain value type: copying it never allocates, so it is safe on the
// servo cycle.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>

#include "tt/core/time.hpp"

namespace tt::can {

/// Largest standard (11-bit) identifier.
constexpr std::uint32_t kMaxStandardId = 0x7FF;
/// Largest extended (29-bit) identifier.
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;

struct Frame {
  std::uint32_t id = 0;  // 11-bit unless `extended`
  std::uint8_t dlc = 0;  // 0..8
  bool extended = false;
  bool rtr = false;    // remote transmission request
  bool error = false;  // an error frame reported by the controller (SocketCAN)
  std::array<std::uint8_t, 8> data{};
  /// Receive time on CLOCK_MONOTONIC (ns), set by the bus that delivered it;
  /// 0 on frames not received yet.
  Nanos timestamp = 0;

  /// A data frame with standard id and the given bytes (at most 8 are used).
  static constexpr Frame make(std::uint32_t id,
                              std::initializer_list<std::uint8_t> bytes) noexcept {
    Frame f;
    f.id = id;
    for (std::uint8_t b : bytes) {
      if (f.dlc == 8) break;
      f.data[f.dlc++] = b;
    }
    return f;
  }

  /// Frames are equal when what travels on the wire is equal (not the stamp).
  friend bool operator==(const Frame& a, const Frame& b) noexcept {
    if (a.id != b.id || a.dlc != b.dlc || a.extended != b.extended || a.rtr != b.rtr ||
        a.error != b.error) {
      return false;
    }
    for (std::uint8_t i = 0; i < a.dlc && i < 8; ++i) {
      if (a.data[i] != b.data[i]) return false;
    }
    return true;
  }
};

/// True if id, dlc and flags describe a frame a CAN controller can send.
constexpr bool isValid(const Frame& f) noexcept {
  if (f.dlc > 8 || f.error) return false;
  return f.extended ? f.id <= kMaxExtendedId : f.id <= kMaxStandardId;
}

// Little-endian field access, as CANopen lays out every multi-byte value.
constexpr std::uint16_t getU16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
constexpr std::uint32_t getU32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
constexpr void putU16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void putU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace tt::can
