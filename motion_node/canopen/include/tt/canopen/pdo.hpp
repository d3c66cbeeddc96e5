// The process data of cyclic synchronous position mode, packed as the PDO
// mappings configured at start-up lay them out (little endian):
//   RPDO1 (0x200+id): controlword 0x6040 (u16) | target position 0x607A (i32)
//   TPDO1 (0x180+id): statusword 0x6041 (u16) | position actual 0x6064 (i32)
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "tt/can/frame.hpp"
#include "tt/canopen/cob.hpp"

namespace tt::canopen {

/// One mapped object: index, sub-index, length in bits, as a mapping entry
/// (0xIIIISSLL) in 0x1600/0x1A00.
struct PdoEntry {
  std::uint16_t index;
  std::uint8_t sub;
  std::uint8_t bits;
  [[nodiscard]] constexpr std::uint32_t mappingValue() const noexcept {
    return (static_cast<std::uint32_t>(index) << 16) | (static_cast<std::uint32_t>(sub) << 8) |
           bits;
  }
};

constexpr std::array<PdoEntry, 2> kCspRpdoMapping{{{0x6040, 0, 16}, {0x607A, 0, 32}}};
constexpr std::array<PdoEntry, 2> kCspTpdoMapping{{{0x6041, 0, 16}, {0x6064, 0, 32}}};
constexpr std::uint8_t kCspPdoBytes = 6;

struct CspCommand {
  std::uint16_t controlword = 0;
  std::int32_t target_position = 0;  // encoder counts
};

struct CspFeedback {
  std::uint16_t statusword = 0;
  std::int32_t actual_position = 0;  // encoder counts
};

constexpr can::Frame encodeRpdo(std::uint8_t node, const CspCommand& c) noexcept {
  can::Frame f;
  f.id = cob::rpdo1(node);
  f.dlc = kCspPdoBytes;
  can::putU16(&f.data[0], c.controlword);
  can::putU32(&f.data[2], static_cast<std::uint32_t>(c.target_position));
  return f;
}

constexpr std::optional<CspCommand> decodeRpdo(const can::Frame& f) noexcept {
  if (f.dlc != kCspPdoBytes || f.rtr) return std::nullopt;
  return CspCommand{can::getU16(&f.data[0]), static_cast<std::int32_t>(can::getU32(&f.data[2]))};
}

constexpr can::Frame encodeTpdo(std::uint8_t node, const CspFeedback& fb) noexcept {
  can::Frame f;
  f.id = cob::tpdo1(node);
  f.dlc = kCspPdoBytes;
  can::putU16(&f.data[0], fb.statusword);
  can::putU32(&f.data[2], static_cast<std::uint32_t>(fb.actual_position));
  return f;
}

/// nullopt when the length is not the mapped 6 bytes (a drive with another
/// mapping must not be read as ours).
constexpr std::optional<CspFeedback> decodeTpdo(const can::Frame& f) noexcept {
  if (f.dlc != kCspPdoBytes || f.rtr) return std::nullopt;
  return CspFeedback{can::getU16(&f.data[0]), static_cast<std::int32_t>(can::getU32(&f.data[2]))};
}

}  // namespace tt::canopen
