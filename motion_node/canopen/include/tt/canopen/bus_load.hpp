// Bus load of a cyclic PDO layout at a given bit rate, counting every bit of
// a classic CAN frame with worst-case bit stuffing (one stuff bit per 4 bits
// of the stuffed region after the first, Tindell/Davis):
//   standard id: 34 + 8n bits stuffed (SOF..CRC), 13 not (CRC delim, ACK, EOF, IFS)
//   extended id: 54 + 8n stuffed, 13 not
//   worst case = stuffed + 13 + floor((stuffed - 1) / 4)
#pragma once

#include <cstdint>

namespace tt::canopen {

constexpr std::uint32_t frameBitsWorstCase(std::uint8_t dlc, bool extended = false) noexcept {
  const std::uint32_t stuffed = (extended ? 54U : 34U) + 8U * dlc;
  return stuffed + 13U + (stuffed - 1U) / 4U;
}

struct CyclicLayout {
  int nodes = 7;
  std::uint8_t rpdo_bytes = 6;
  std::uint8_t tpdo_bytes = 6;
  bool sync = true;
  double cycle_s = 0.003;
  double bitrate = 1e6;
  double heartbeat_period_s = 0.1;  // 0 = no heartbeats
};

struct BusLoad {
  std::uint32_t bits_per_cycle = 0;  // SYNC + RPDOs + TPDOs
  double heartbeat_bits_per_cycle = 0;
  double load = 0;  // fraction of the bit rate used, heartbeats included
};

constexpr BusLoad computeBusLoad(const CyclicLayout& l) noexcept {
  BusLoad b;
  b.bits_per_cycle = (l.sync ? frameBitsWorstCase(0) : 0U) +
                     static_cast<std::uint32_t>(l.nodes) *
                         (frameBitsWorstCase(l.rpdo_bytes) + frameBitsWorstCase(l.tpdo_bytes));
  if (l.heartbeat_period_s > 0) {
    b.heartbeat_bits_per_cycle =
        l.nodes * static_cast<double>(frameBitsWorstCase(1)) * l.cycle_s / l.heartbeat_period_s;
  }
  b.load = (b.bits_per_cycle + b.heartbeat_bits_per_cycle) / (l.bitrate * l.cycle_s);
  return b;
}

}  // namespace tt::canopen
