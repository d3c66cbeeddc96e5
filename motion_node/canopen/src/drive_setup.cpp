#include "tt/canopen/drive_setup.hpp"

#include <fmt/format.h>

#include "tt/canopen/cia402.hpp"
#include "tt/canopen/cob.hpp"
#include "tt/canopen/pdo.hpp"

namespace tt::canopen {
namespace {

constexpr std::uint32_t kCobInvalid = 0x80000000U;

template <std::size_t N>
bool mapPdo(SdoClient& sdo, std::uint16_t comm, std::uint16_t map, std::uint32_t cob_id,
            const std::array<PdoEntry, N>& entries, DriveSetupResult& r) {
  auto ok = [&](std::error_code ec) {
    if (ec) r.error = sdo.lastError();
    return !ec;
  };
  if (!ok(sdo.write<std::uint32_t>(comm, 1, cob_id | kCobInvalid))) return false;
  if (!ok(sdo.write<std::uint8_t>(map, 0, 0))) return false;
  for (std::size_t i = 0; i < N; ++i) {
    if (!ok(sdo.write<std::uint32_t>(map, static_cast<std::uint8_t>(i + 1),
                                     entries[i].mappingValue()))) {
      return false;
    }
  }
  if (!ok(sdo.write<std::uint8_t>(map, 0, static_cast<std::uint8_t>(N)))) return false;
  if (!ok(sdo.write<std::uint8_t>(comm, 2, 1))) return false;  // synchronous, every SYNC
  return ok(sdo.write<std::uint32_t>(comm, 1, cob_id));
}

}  // namespace

DriveSetupResult configureCspDrive(SdoClient& sdo, const DriveSetupOptions& options) {
  DriveSetupResult r;
  const std::uint8_t node = sdo.node();
  auto ok = [&](std::error_code ec) {
    if (ec) r.error = sdo.lastError();
    return !ec;
  };
  if (!ok(sdo.read<std::uint32_t>(0x1000, 0, r.device_type))) return r;
  if ((r.device_type & 0xFFFF) != 402) {
    r.error = fmt::format("node {}: device type 0x1000 = 0x{:08X} is not a CiA 402 drive", node,
                          r.device_type);
    return r;
  }
  if (!ok(sdo.write<std::uint16_t>(0x1017, 0, options.heartbeat_period_ms))) return r;
  if (!mapPdo(sdo, 0x1400, 0x1600, cob::rpdo1(node), kCspRpdoMapping, r)) return r;
  if (!mapPdo(sdo, 0x1800, 0x1A00, cob::tpdo1(node), kCspTpdoMapping, r)) return r;
  if (!ok(sdo.write<std::int8_t>(0x6060, 0, cia402::kModeCyclicSyncPosition))) return r;
  if (!ok(sdo.read<std::int8_t>(0x6061, 0, r.mode_display))) return r;
  if (r.mode_display != cia402::kModeCyclicSyncPosition) {
    r.error = fmt::format(
        "node {}: modes of operation display 0x6061 = {} after writing 8 (cyclic synchronous "
        "position) to 0x6060",
        node, r.mode_display);
    return r;
  }
  if (!ok(sdo.write<std::uint8_t>(0x60C2, 1, options.interpolation_period_ms))) return r;
  if (!ok(sdo.write<std::int8_t>(0x60C2, 2, -3))) return r;
  if (!ok(sdo.read<std::uint16_t>(0x6041, 0, r.statusword))) return r;
  if (!ok(sdo.read<std::int32_t>(0x6064, 0, r.position_counts))) return r;
  return r;
}

}  // namespace tt::canopen
