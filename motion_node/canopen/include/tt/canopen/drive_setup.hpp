// Start-up configuration of one CiA 402 drive over SDO, in pre-operational:
//   1. 0x1000 device type must name profile 402 (low 16 bits 0x0192)
//   2. 0x1017 producer heartbeat time (ms)
//   3. RPDO1: 0x1400:01 = 0x80000200+id (invalid), 0x1600:00 = 0,
//      0x1600:01 = 0x60400010, 0x1600:02 = 0x607A0020, 0x1600:00 = 2,
//      0x1400:02 = 1 (synchronous), 0x1400:01 = 0x200+id (valid)
//   4. TPDO1: 0x1800:01 = 0x80000180+id, 0x1A00:00 = 0,
//      0x1A00:01 = 0x60410010, 0x1A00:02 = 0x60640020, 0x1A00:00 = 2,
//      0x1800:02 = 1 (every SYNC), 0x1800:01 = 0x180+id
//   5. 0x6060 = 8 (CSP), then 0x6061 must read 8
//   6. 0x60C2:01 = interpolation period value (u8), 0x60C2:02 = -3 (i8, ms)
//   7. reads 0x6041 statusword and 0x6064 position actual
#pragma once

#include <cstdint>
#include <string>
#include <system_error>

#include "tt/canopen/sdo_client.hpp"

namespace tt::canopen {

struct DriveSetupOptions {
  std::uint16_t heartbeat_period_ms = 100;
  std::uint8_t interpolation_period_ms = 3;
};

struct DriveSetupResult {
  std::uint32_t device_type = 0;
  std::uint16_t statusword = 0;
  std::int32_t position_counts = 0;
  std::int8_t mode_display = 0;
  /// Empty on success; otherwise what failed, naming the node and object.
  std::string error;
};

/// Runs the sequence above; stops at the first failure.
DriveSetupResult configureCspDrive(SdoClient& sdo, const DriveSetupOptions& options);

}  // namespace tt::canopen
