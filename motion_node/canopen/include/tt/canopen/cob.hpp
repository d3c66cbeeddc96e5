// CiA 301 pre-defined connection set: the COB-IDs of the services we use, and
// the classification of a received frame by its COB-ID.
#pragma once

#include <cstdint>

#include "tt/can/frame.hpp"

namespace tt::canopen {

constexpr std::uint8_t kMaxNodeId = 127;

namespace cob {
constexpr std::uint32_t kNmt = 0x000;
constexpr std::uint32_t kSync = 0x080;
constexpr std::uint32_t kEmcyBase = 0x080;  // + node id
constexpr std::uint32_t kTpdo1Base = 0x180;
constexpr std::uint32_t kRpdo1Base = 0x200;
constexpr std::uint32_t kSdoTxBase = 0x580;  // server -> client (responses)
constexpr std::uint32_t kSdoRxBase = 0x600;  // client -> server (requests)
constexpr std::uint32_t kHeartbeatBase = 0x700;

constexpr std::uint32_t emcy(std::uint8_t node) {
  return kEmcyBase + node;
}
constexpr std::uint32_t tpdo1(std::uint8_t node) {
  return kTpdo1Base + node;
}
constexpr std::uint32_t rpdo1(std::uint8_t node) {
  return kRpdo1Base + node;
}
constexpr std::uint32_t sdoTx(std::uint8_t node) {
  return kSdoTxBase + node;
}
constexpr std::uint32_t sdoRx(std::uint8_t node) {
  return kSdoRxBase + node;
}
constexpr std::uint32_t heartbeat(std::uint8_t node) {
  return kHeartbeatBase + node;
}
}  // namespace cob

enum class Service { nmt, sync, emcy, tpdo1, rpdo1, sdo_response, sdo_request, heartbeat, other };

struct Classified {
  Service service = Service::other;
  std::uint8_t node = 0;  // 0 for NMT and SYNC
};

/// What a standard-id frame is, by its COB-ID (function code + node id).
constexpr Classified classify(const can::Frame& f) noexcept {
  if (f.extended || f.error) return {};
  const std::uint32_t fn = f.id & 0x780;
  const auto node = static_cast<std::uint8_t>(f.id & 0x7F);
  if (f.id == cob::kNmt) return {Service::nmt, 0};
  if (f.id == cob::kSync) return {Service::sync, 0};
  if (node == 0) return {};
  switch (fn) {
    case cob::kEmcyBase:
      return {Service::emcy, node};
    case cob::kTpdo1Base:
      return {Service::tpdo1, node};
    case cob::kRpdo1Base:
      return {Service::rpdo1, node};
    case cob::kSdoTxBase:
      return {Service::sdo_response, node};
    case cob::kSdoRxBase:
      return {Service::sdo_request, node};
    case cob::kHeartbeatBase:
      return {Service::heartbeat, node};
    default:
      return {};
  }
}

}  // namespace tt::canopen
