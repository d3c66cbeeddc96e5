#include "tt/drive_sim/drive.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tt::drive_sim {

std::string_view toString(NmtState s) noexcept {
  switch (s) {
    case NmtState::initialising:
      return "initialising";
    case NmtState::stopped:
      return "stopped";
    case NmtState::operational:
      return "operational";
    case NmtState::pre_operational:
      return "pre-operational";
  }
  return "?";
}

std::uint8_t errorRegisterFor(std::uint16_t code) noexcept {
  if (code == kEmcyNoError) return 0;
  std::uint8_t reg = 0x01;  // generic error, set with every error
  switch (code >> 12) {
    case 0x2:
      reg |= 0x02;  // current
      break;
    case 0x3:
      reg |= 0x04;  // voltage
      break;
    case 0x4:
      reg |= 0x08;  // temperature
      break;
    case 0x8:
      // 0x86xx positioning controller errors are device profile specific;
      // the rest of 0x8xxx are monitoring/communication.
      reg |= ((code >> 8) == 0x86) ? 0x20 : 0x10;
      break;
    default:
      break;
  }
  return reg;
}

namespace {

constexpr std::uint32_t kCobInvalid = 0x80000000u;
constexpr std::uint32_t kCobExtended = 0x20000000u;

// CiA 301 table 3: identifiers a PDO must not use.
bool restrictedCobId(std::uint32_t id) noexcept {
  return id == 0x000 || (id >= 0x001 && id <= 0x07F) || (id >= 0x101 && id <= 0x180) ||
         (id >= 0x581 && id <= 0x5FF) || (id >= 0x601 && id <= 0x67F) ||
         (id >= 0x6E0 && id <= 0x6FF) || (id >= 0x701 && id <= 0x77F) || id >= 0x780;
}

bool isRpdoComm(std::uint16_t i) noexcept {
  return i >= 0x1400 && i < 0x1400 + kPdoCount;
}
bool isRpdoMap(std::uint16_t i) noexcept {
  return i >= 0x1600 && i < 0x1600 + kPdoCount;
}
bool isTpdoComm(std::uint16_t i) noexcept {
  return i >= 0x1800 && i < 0x1800 + kPdoCount;
}
bool isTpdoMap(std::uint16_t i) noexcept {
  return i >= 0x1A00 && i < 0x1A00 + kPdoCount;
}

std::uint32_t mapping(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) noexcept {
  return (static_cast<std::uint32_t>(index) << 16) | (static_cast<std::uint32_t>(sub) << 8) | bits;
}

std::int64_t roundToInt(double v) noexcept {
  return static_cast<std::int64_t>(std::llround(v));
}

}  // namespace

Drive::Drive(const DriveConfig& config, can::Bus& bus)
    : node_id_(config.node_id),
      bus_(bus),
      sdo_(od_, config.sdo_timeout),
      joint_(config.joint),
      joint_params_(config.joint) {
  if (config.node_id < 1 || config.node_id > 127) {
    throw std::invalid_argument("drive: node id " + std::to_string(config.node_id) +
                                " outside 1-127");
  }
  const JointParams& j = config.joint;
  if (!(j.gear_ratio > 0) || j.counts_per_rev <= 0 || !(j.substep_s > 0) ||
      !(j.torque_constant_nm_per_a > 0) || !(j.motor_inertia_kgm2 > 0) || !(j.peak_current_a > 0) ||
      !(j.max_motor_speed_rad_s > 0) || !(j.current_loop_time_constant_s > 0)) {
    throw std::invalid_argument("drive " + std::to_string(config.node_id) +
                                ": joint parameters must be positive");
  }
  if (config.device_name.size() > kMaxEntryBytes) {
    throw std::invalid_argument("drive: device name longer than 32 bytes");
  }
  buildDictionary(config);
  od_.setObserver(this);
  joint_.setJointAngle(config.initial_joint_angle_rad);
  rebuildPdos();
}

void Drive::buildDictionary(const DriveConfig& c) {
  using enum DataType;
  using enum Access;
  const std::int64_t n = node_id_;
  // Communication profile (CiA 301).
  od_.addNumber(0x1000, 0, u32, constant, 0x00020192, "device type: CiA 402 servo drive");
  od_.addNumber(0x1001, 0, u8, ro, 0, "error register", PdoMapping::tx);
  od_.addNumber(0x1003, 0, u8, rw, 0, "number of errors", PdoMapping::none, 0, 0);
  for (std::uint8_t s = 1; s <= 4; ++s) {
    od_.addNumber(0x1003, s, u32, ro, 0, "standard error field");
  }
  od_.addNumber(0x1005, 0, u32, rw, 0x80, "COB-ID SYNC");
  od_.addString(0x1008, 0, constant, c.device_name, kMaxEntryBytes, "manufacturer device name");
  od_.addString(0x1009, 0, constant, "emulated", 16, "manufacturer hardware version");
  od_.addString(0x100A, 0, constant, "tt-drive-sim 1.0", 16, "manufacturer software version");
  od_.addNumber(0x1014, 0, u32, ro, 0x80 + n, "COB-ID EMCY");
  od_.addNumber(0x1017, 0, u16, rw, 0, "producer heartbeat time (ms)");
  od_.addNumber(0x1018, 0, u8, constant, 4, "identity: highest sub-index");
  od_.addNumber(0x1018, 1, u32, constant, 0, "vendor id (none: emulator)");
  od_.addNumber(0x1018, 2, u32, constant, 0x54540402, "product code");
  od_.addNumber(0x1018, 3, u32, constant, 0x00010000, "revision number");
  od_.addNumber(0x1018, 4, u32, constant, n, "serial number");
  // Predefined connection set: PDO1 enabled, PDO2-4 present but invalid.
  static constexpr std::uint32_t kRpdoBase[kPdoCount] = {0x200, 0x300, 0x400, 0x500};
  static constexpr std::uint32_t kTpdoBase[kPdoCount] = {0x180, 0x280, 0x380, 0x480};
  for (std::uint16_t i = 0; i < kPdoCount; ++i) {
    const std::int64_t invalid = i == 0 ? 0 : kCobInvalid;
    od_.addNumber(0x1400 + i, 0, u8, constant, 2, "RPDO communication: highest sub-index");
    od_.addNumber(0x1400 + i, 1, u32, rw, invalid | (kRpdoBase[i] + n), "RPDO COB-ID");
    od_.addNumber(0x1400 + i, 2, u8, rw, 0xFF, "RPDO transmission type");
    od_.addNumber(0x1600 + i, 0, u8, rw, i == 0 ? 2 : 0, "RPDO number of mapped objects",
                  PdoMapping::none, 0, 8);
    for (std::uint8_t s = 1; s <= 8; ++s) {
      std::int64_t v = 0;
      if (i == 0 && s == 1) v = mapping(0x6040, 0, 16);
      if (i == 0 && s == 2) v = mapping(0x607A, 0, 32);
      od_.addNumber(0x1600 + i, s, u32, rw, v, "RPDO mapped object");
    }
    od_.addNumber(0x1800 + i, 0, u8, constant, 5, "TPDO communication: highest sub-index");
    od_.addNumber(0x1800 + i, 1, u32, rw, invalid | (kTpdoBase[i] + n), "TPDO COB-ID");
    od_.addNumber(0x1800 + i, 2, u8, rw, 1, "TPDO transmission type");
    od_.addNumber(0x1800 + i, 3, u16, rw, 0, "TPDO inhibit time (100 us)");
    od_.addNumber(0x1800 + i, 5, u16, rw, 0, "TPDO event timer (ms)");
    od_.addNumber(0x1A00 + i, 0, u8, rw, i == 0 ? 2 : 0, "TPDO number of mapped objects",
                  PdoMapping::none, 0, 8);
    for (std::uint8_t s = 1; s <= 8; ++s) {
      std::int64_t v = 0;
      if (i == 0 && s == 1) v = mapping(0x6041, 0, 16);
      if (i == 0 && s == 2) v = mapping(0x6064, 0, 32);
      od_.addNumber(0x1A00 + i, s, u32, rw, v, "TPDO mapped object");
    }
  }
  // Manufacturer specific: a writable label, long enough for segmented SDO.
  od_.addString(0x2000, 0, rw, "", 24, "drive label");

  // Device profile (CiA 402).
  const JointParams& j = c.joint;
  const double counts_per_motor_rad =
      static_cast<double>(j.counts_per_rev) / (2.0 * std::numbers::pi);
  std::int64_t qs_decel = c.quick_stop_deceleration;
  if (qs_decel == 0) {
    // Half the peak torque over the total inertia: a ramp the current
    // controller can follow with margin for friction.
    const double inertia =
        j.motor_inertia_kgm2 + j.load_inertia_kgm2 / (j.gear_ratio * j.gear_ratio);
    qs_decel = roundToInt(0.5 * j.torque_constant_nm_per_a * j.peak_current_a / inertia *
                          counts_per_motor_rad);
  }
  od_.addNumber(0x6007, 0, i16, rw, 3, "abort connection option code", PdoMapping::none, 0, 3);
  od_.addNumber(0x603F, 0, u16, ro, 0, "error code", PdoMapping::tx);
  od_.addNumber(0x6040, 0, u16, rw, 0, "controlword", PdoMapping::rx);
  od_.addNumber(0x6041, 0, u16, ro, 0, "statusword", PdoMapping::tx);
  od_.addNumber(0x605A, 0, i16, rw, 2, "quick stop option code", PdoMapping::none, 0, 6);
  od_.addNumber(0x605E, 0, i16, rw, 2, "fault reaction option code", PdoMapping::none, 0, 2);
  od_.addNumber(0x6060, 0, i8, rw, kModeNone, "modes of operation", PdoMapping::rx);
  od_.addNumber(0x6061, 0, i8, ro, kModeNone, "modes of operation display", PdoMapping::tx);
  od_.addNumber(0x6062, 0, i32, ro, 0, "position demand value", PdoMapping::tx);
  od_.addNumber(0x6063, 0, i32, ro, 0, "position actual internal value", PdoMapping::tx);
  od_.addNumber(0x6064, 0, i32, ro, 0, "position actual value", PdoMapping::tx);
  od_.addNumber(0x6065, 0, u32, rw, c.following_error_window, "following error window");
  od_.addNumber(0x6066, 0, u16, rw, c.following_error_timeout_ms, "following error time out");
  od_.addNumber(0x606C, 0, i32, ro, 0, "velocity actual value (counts/s)", PdoMapping::tx);
  od_.addNumber(0x6073, 0, u16, ro, roundToInt(1000.0 * j.peak_current_a / j.rated_current_a),
                "max current (per mille of rated)");
  od_.addNumber(0x6075, 0, u32, ro, roundToInt(1000.0 * j.rated_current_a),
                "motor rated current (mA)");
  od_.addNumber(0x6077, 0, i16, ro, 0, "torque actual value (per mille)", PdoMapping::tx);
  od_.addNumber(0x6078, 0, i16, ro, 0, "current actual value (per mille)", PdoMapping::tx);
  od_.addNumber(0x607A, 0, i32, rw, 0, "target position", PdoMapping::rx);
  od_.addNumber(0x6080, 0, u32, ro,
                roundToInt(j.max_motor_speed_rad_s * 60.0 / (2.0 * std::numbers::pi)),
                "max motor speed (rpm)");
  od_.addNumber(0x6085, 0, u32, rw, qs_decel, "quick stop deceleration (counts/s^2)",
                PdoMapping::none, 1, UINT32_MAX);
  od_.addNumber(0x608F, 0, u8, constant, 2, "position encoder resolution: highest sub-index");
  od_.addNumber(0x608F, 1, u32, ro, j.counts_per_rev, "encoder increments");
  od_.addNumber(0x608F, 2, u32, ro, 1, "motor revolutions");
  // Gear ratio as a fraction with three decimals (harmonic drives are 50:1, 100:1, 160:1 ...).
  const std::int64_t motor_revs = roundToInt(j.gear_ratio * 1000.0);
  const bool whole = motor_revs % 1000 == 0;
  od_.addNumber(0x6091, 0, u8, constant, 2, "gear ratio: highest sub-index");
  od_.addNumber(0x6091, 1, u32, ro, whole ? motor_revs / 1000 : motor_revs, "motor revolutions");
  od_.addNumber(0x6091, 2, u32, ro, whole ? 1 : 1000, "shaft revolutions");
  od_.addNumber(0x60C2, 0, u8, constant, 2, "interpolation time period: highest sub-index");
  od_.addNumber(0x60C2, 1, u8, rw, 1, "interpolation time period value", PdoMapping::none, 1, 255);
  od_.addNumber(0x60C2, 2, i8, rw, -3, "interpolation time index", PdoMapping::none, -6, -1);
  od_.addNumber(0x60F4, 0, i32, ro, 0, "following error actual value", PdoMapping::tx);
  od_.addNumber(0x6502, 0, u32, ro, 1u << 7, "supported drive modes: cyclic sync position");
}

Nanos Drive::interpolationPeriod() const noexcept {
  Nanos period = od_.get(0x60C2, 1);
  for (std::int64_t e = 9 + od_.get(0x60C2, 2); e > 0; --e) period *= 10;
  return std::max<Nanos>(period, 1);
}

// ---------------------------------------------------------------- SDO rules

SdoAbort Drive::validateMappingEntry(std::uint16_t mapping_index,
                                     std::uint32_t value) const noexcept {
  const auto index = static_cast<std::uint16_t>(value >> 16);
  const auto sub = static_cast<std::uint8_t>(value >> 8);
  const auto bits = static_cast<std::uint8_t>(value);
  const ObjectEntry* e = od_.find(index, sub);
  if (!e) return od_.locate(index, sub);
  const PdoMapping wanted = isRpdoMap(mapping_index) ? PdoMapping::rx : PdoMapping::tx;
  if (e->pdo != wanted || bits != e->capacity * 8) return SdoAbort::not_mappable;
  return SdoAbort::none;
}

SdoAbort Drive::validateMapping(std::uint16_t mapping_index, std::uint8_t count) const noexcept {
  unsigned bits = 0;
  for (std::uint8_t s = 1; s <= count; ++s) {
    const auto v = static_cast<std::uint32_t>(od_.get(mapping_index, s));
    if (SdoAbort a = validateMappingEntry(mapping_index, v); a != SdoAbort::none) return a;
    bits += v & 0xFF;
  }
  return bits > 64 ? SdoAbort::pdo_length_exceeded : SdoAbort::none;
}

SdoAbort Drive::validateWrite(const ObjectEntry& e, std::span<const std::uint8_t> data) noexcept {
  const std::int64_t v = decodeNumber(e.type, data);
  const std::uint16_t i = e.index;
  if ((isRpdoComm(i) || isTpdoComm(i)) && e.subindex == 1) {
    const auto current = static_cast<std::uint32_t>(od_.get(i, 1));
    const auto next = static_cast<std::uint32_t>(v);
    if (next & kCobExtended) return SdoAbort::invalid_value;  // 29-bit ids not supported
    const bool stays_valid = !(current & kCobInvalid) && !(next & kCobInvalid);
    // CiA 301: the identifier of a valid PDO cannot change.
    if (stays_valid && (current & 0x7FF) != (next & 0x7FF)) return SdoAbort::invalid_value;
    if (!(next & kCobInvalid) && restrictedCobId(next & 0x7FF)) return SdoAbort::invalid_value;
    return SdoAbort::none;
  }
  if ((isRpdoComm(i) || isTpdoComm(i)) && e.subindex == 2) {
    // Synchronous 0-240, event driven 254/255; RTR-only types are not offered.
    return (v <= 240 || v == 254 || v == 255) ? SdoAbort::none : SdoAbort::invalid_value;
  }
  if (isRpdoMap(i) || isTpdoMap(i)) {
    const auto comm = static_cast<std::uint16_t>(i - 0x200);  // 0x16xx -> 0x14xx, 0x1Axx -> 0x18xx
    const bool pdo_valid = !(static_cast<std::uint32_t>(od_.get(comm, 1)) & kCobInvalid);
    // CiA 301 7.5.2.36: the mapping changes only while the PDO is invalid
    // and, for the entries, while sub-index 0 is 0.
    if (pdo_valid) return SdoAbort::device_state;
    if (e.subindex == 0) return validateMapping(i, static_cast<std::uint8_t>(v));
    if (od_.get(i, 0) != 0) return SdoAbort::device_state;
    if (v == 0) return SdoAbort::none;
    return validateMappingEntry(i, static_cast<std::uint32_t>(v));
  }
  switch (i) {
    case 0x1005:
      // We consume SYNC, never produce it (bit 30).
      return (v & 0x40000000) || (v & kCobExtended) ? SdoAbort::invalid_value : SdoAbort::none;
    case 0x6060:
      // Only cyclic synchronous position (and no mode) is implemented.
      return (v == kModeNone || v == kModeCyclicSyncPosition) ? SdoAbort::none
                                                              : SdoAbort::invalid_value;
    case 0x605A:
      return (v == 3 || v == 4) ? SdoAbort::invalid_value : SdoAbort::none;
    default:
      return SdoAbort::none;
  }
}

void Drive::afterWrite(const ObjectEntry& e) noexcept {
  const std::uint16_t i = e.index;
  if (isRpdoComm(i) || isTpdoComm(i) || isRpdoMap(i) || isTpdoMap(i)) {
    rebuildPdos();
    return;
  }
  switch (i) {
    case 0x1003:
      for (std::uint8_t s = 1; s <= 4; ++s) od_.set(0x1003, s, 0);
      break;
    case 0x1017:
      next_heartbeat_ = now_ + od_.get(0x1017) * kNanosPerMilli;
      break;
    case 0x6040:
      onControlword();
      break;
    case 0x6060:
      od_.set(0x6061, 0, od_.get(0x6060));
      // A mode change restarts interpolation from where the drive stands.
      segment_from_ = target_ = demand_;
      demand_velocity_ = 0;
      break;
    case 0x605A:
      power_.setQuickStopOption(static_cast<std::int16_t>(od_.get(0x605A)));
      break;
    case 0x607A:
      onTarget();
      break;
    default:
      break;
  }
}

// ---------------------------------------------------------------- PDOs

void Drive::rebuildPdos() noexcept {
  auto build = [this](Pdo& p, std::uint16_t comm, std::uint16_t map) {
    p = Pdo{};
    const auto cob = static_cast<std::uint32_t>(od_.get(comm, 1));
    p.cob_id = cob & 0x7FF;
    p.valid = !(cob & kCobInvalid);
    p.transmission = static_cast<std::uint8_t>(od_.get(comm, 2));
    p.count = static_cast<std::uint8_t>(od_.get(map, 0));
    for (std::uint8_t s = 1; s <= p.count; ++s) {
      const auto v = static_cast<std::uint32_t>(od_.get(map, s));
      p.objects[s - 1] =
          od_.findMutable(static_cast<std::uint16_t>(v >> 16), static_cast<std::uint8_t>(v >> 8));
      if (p.objects[s - 1]) {
        p.bytes = static_cast<std::uint8_t>(p.bytes + p.objects[s - 1]->capacity);
      }
    }
  };
  for (std::uint16_t i = 0; i < kPdoCount; ++i) {
    build(rpdo_[i], 0x1400 + i, 0x1600 + i);
    build(tpdo_[i], 0x1800 + i, 0x1A00 + i);
    tpdo_[i].inhibit_100us = static_cast<std::uint16_t>(od_.get(0x1800 + i, 3));
    tpdo_[i].event_timer_ms = static_cast<std::uint16_t>(od_.get(0x1800 + i, 5));
  }
}

void Drive::applyRpdo(Pdo& pdo, const std::uint8_t* data) noexcept {
  bool controlword = false;
  bool target = false;
  bool mode = false;
  std::size_t offset = 0;
  for (std::uint8_t k = 0; k < pdo.count; ++k) {
    ObjectEntry* e = pdo.objects[k];
    if (!e) continue;
    od_.setRaw(*e, std::span(data + offset, e->capacity));
    offset += e->capacity;
    controlword |= e->index == 0x6040;
    target |= e->index == 0x607A;
    mode |= e->index == 0x6060;
  }
  if (mode) afterWrite(*od_.find(0x6060, 0));
  if (controlword) onControlword();
  if (target) onTarget();
}

can::Frame Drive::buildTpdo(const Pdo& pdo) noexcept {
  can::Frame f;
  f.id = pdo.cob_id;
  std::size_t offset = 0;
  for (std::uint8_t k = 0; k < pdo.count; ++k) {
    const ObjectEntry* e = pdo.objects[k];
    if (!e) continue;
    std::copy_n(e->value.begin(), e->capacity,
                f.data.begin() + static_cast<std::ptrdiff_t>(offset));
    offset += e->capacity;
  }
  f.dlc = static_cast<std::uint8_t>(offset);
  return f;
}

void Drive::sendTpdo(Pdo& pdo, bool synchronous) noexcept {
  updateMeasuredObjects();
  const can::Frame f = buildTpdo(pdo);
  std::copy(f.data.begin(), f.data.end(), pdo.last_sent.begin());
  pdo.sent_once = true;
  pdo.last_sent_time = now_;
  if (synchronous && tpdo_drop_) {
    ++counters_.tpdos_dropped;
    return;
  }
  if (synchronous && tpdo_delay_ > 0) {
    if (delayed_count_ == delayed_.size()) {
      ++counters_.tpdos_dropped;
      return;
    }
    delayed_[delayed_count_++] = Delayed{f, now_ + tpdo_delay_};
    return;
  }
  ++counters_.tpdos_sent;
  send(f);
}

void Drive::serviceEventTpdos() noexcept {
  for (Pdo& p : tpdo_) {
    if (!p.valid || p.transmission < 254 || p.count == 0) continue;
    if (p.sent_once && now_ - p.last_sent_time < Nanos{p.inhibit_100us} * 100 * kNanosPerMicro) {
      continue;
    }
    updateMeasuredObjects();
    const can::Frame f = buildTpdo(p);
    const bool changed =
        !p.sent_once || !std::equal(f.data.begin(), f.data.end(), p.last_sent.begin());
    const bool timer = p.event_timer_ms > 0 && now_ >= p.next_event;
    if (changed || timer) {
      sendTpdo(p, false);
      if (p.event_timer_ms > 0) p.next_event = now_ + Nanos{p.event_timer_ms} * kNanosPerMilli;
    }
  }
}

// ---------------------------------------------------------------- CiA 402

std::uint16_t Drive::statusword() const noexcept {
  std::uint16_t sw = power_.statusword();
  const PowerState s = power_.state();
  if (s == PowerState::operation_enabled && od_.get(0x6061) == kModeCyclicSyncPosition) {
    sw |= kSwDriveFollowsTarget;
  }
  if (following_error_) sw |= kSwFollowingError;
  if (power_.powered() && joint_.limitActive()) sw |= kSwInternalLimit;
  if (joint_.i2t() > 0.8 * joint_params_.i2t_limit_a2s) sw |= kSwWarning;
  return sw;
}

void Drive::updateMeasuredObjects() noexcept {
  const std::int32_t actual = joint_.positionCounts();
  od_.set(0x6064, 0, actual);
  od_.set(0x6063, 0, actual);
  od_.set(0x6062, 0, roundToInt(demand_));
  od_.set(0x606C, 0, roundToInt(joint_.velocityCountsPerS()));
  od_.set(0x60F4, 0, roundToInt(demand_) - actual);
  const std::int64_t per_mille =
      roundToInt(1000.0 * joint_.current() / joint_params_.rated_current_a);
  od_.set(0x6078, 0, std::clamp<std::int64_t>(per_mille, INT16_MIN, INT16_MAX));
  od_.set(0x6077, 0, std::clamp<std::int64_t>(per_mille, INT16_MIN, INT16_MAX));
  od_.set(0x6041, 0, statusword());
}

void Drive::onControlword() noexcept {
  const PowerState before = power_.state();
  if (power_.applyControlword(static_cast<std::uint16_t>(od_.get(0x6040)))) enterState(before);
}

void Drive::onTarget() noexcept {
  if (power_.state() != PowerState::operation_enabled ||
      od_.get(0x6061) != kModeCyclicSyncPosition) {
    return;  // CSP targets are ignored unless operation is enabled in CSP
  }
  segment_from_ = demand_;
  target_ = static_cast<double>(od_.get(0x607A));
  segment_start_ = now_;
}

void Drive::enterState(PowerState before) noexcept {
  const PowerState after = power_.state();
  const double actual = joint_.positionCounts();
  if (after == PowerState::operation_enabled && before != PowerState::operation_enabled) {
    // Start holding where the joint stands: never jump to a stale target.
    demand_ = segment_from_ = target_ = actual;
    demand_velocity_ = 0;
    segment_start_ = now_;
    following_error_time_s_ = 0;
    following_error_ = false;
  }
  if (after == PowerState::quick_stop_active) {
    demand_ = actual;
    demand_velocity_ = joint_.velocityCountsPerS();
  }
  if (before == PowerState::fault && after == PowerState::switch_on_disabled) {
    active_fault_ = 0;
    following_error_ = false;
    following_error_time_s_ = 0;
    od_.set(0x603F, 0, 0);
    od_.set(0x1001, 0, 0);
    joint_.resetController();
    sendEmcy(kEmcyNoError);
  }
  if (!power_.powered()) {
    demand_ = actual;
    demand_velocity_ = 0;
  }
  updateMeasuredObjects();
}

void Drive::raiseFault(std::uint16_t code) noexcept {
  const PowerState before = power_.state();
  if (before == PowerState::fault || before == PowerState::fault_reaction_active) return;
  const bool was_powered = power_.powered();
  power_.raiseFault();
  active_fault_ = code;
  od_.set(0x603F, 0, code);
  od_.set(0x1001, 0, od_.get(0x1001) | errorRegisterFor(code));
  // Error history: newest in sub-index 1.
  for (std::uint8_t s = 4; s > 1; --s) od_.set(0x1003, s, od_.get(0x1003, s - 1));
  od_.set(0x1003, 1, code);
  od_.set(0x1003, 0, std::min<std::int64_t>(od_.get(0x1003) + 1, 4));
  sendEmcy(code);
  if (was_powered && od_.get(0x605E) != 0) {
    // Fault reaction: ramp to rest on the quick stop deceleration.
    demand_ = joint_.positionCounts();
    demand_velocity_ = joint_.velocityCountsPerS();
  } else {
    power_.faultReactionComplete();
    demand_ = joint_.positionCounts();
    demand_velocity_ = 0;
  }
  updateMeasuredObjects();
}

void Drive::injectFault(std::uint16_t code, Nanos now) noexcept {
  if (!powered_on_) return;
  now_ = now;
  advanceTo(now);
  raiseFault(code);
}

// ---------------------------------------------------------------- time

void Drive::advanceTo(Nanos now) noexcept {
  const auto substep = std::max<Nanos>(1, fromSeconds(joint_params_.substep_s));
  while (last_advance_ < now) {
    const Nanos dt = std::min(substep, now - last_advance_);
    last_advance_ += dt;
    controlTick(toSeconds(dt), last_advance_);
  }
}

void Drive::controlTick(double h, Nanos t) noexcept {
  const PowerState state = power_.state();
  const bool powered = power_.powered();
  if (state == PowerState::operation_enabled) {
    if (od_.get(0x6061) == kModeCyclicSyncPosition) {
      const double period = static_cast<double>(interpolationPeriod());
      const double frac = std::clamp(static_cast<double>(t - segment_start_) / period, 0.0, 1.0);
      demand_ = segment_from_ + (target_ - segment_from_) * frac;
      // Feed-forward of the segment for every tick that overlaps it (the
      // tick ending exactly at the segment's end included).
      const bool in_segment = static_cast<double>(t - segment_start_) - h * 1e9 < period;
      demand_velocity_ = in_segment ? (target_ - segment_from_) / (period * 1e-9) : 0.0;
    } else {
      demand_velocity_ = 0;  // no mode: hold
    }
  } else if (state == PowerState::quick_stop_active || state == PowerState::fault_reaction_active) {
    const double dv = static_cast<double>(od_.get(0x6085)) * h;
    demand_velocity_ = std::abs(demand_velocity_) <= dv
                           ? 0.0
                           : demand_velocity_ - std::copysign(dv, demand_velocity_);
    demand_ += demand_velocity_ * h;
  } else {
    demand_ = joint_.positionCounts();
    demand_velocity_ = 0;
  }

  joint_.advance(h, powered, demand_, demand_velocity_);

  if (powered && demand_velocity_ == 0) {
    const PowerState before = power_.state();
    if (before == PowerState::quick_stop_active) power_.quickStopComplete();
    if (before == PowerState::fault_reaction_active) power_.faultReactionComplete();
    if (power_.state() != before) enterState(before);
  }
  if (power_.state() == PowerState::operation_enabled) {
    const double error = std::abs(demand_ - joint_.positionCounts());
    const auto window = static_cast<std::uint32_t>(od_.get(0x6065));
    if (window != 0xFFFFFFFFu && error > window) {
      following_error_ = true;
      following_error_time_s_ += h;
      if (following_error_time_s_ * 1000.0 > static_cast<double>(od_.get(0x6066))) {
        raiseFault(kEmcyFollowingError);
      }
    } else {
      following_error_ = false;
      following_error_time_s_ = 0;
    }
  }
  if (power_.powered() && joint_.overCurrent()) raiseFault(kEmcyOverCurrent);
}

// ---------------------------------------------------------------- NMT and frames

void Drive::send(const can::Frame& frame) noexcept {
  if (silent_) return;
  if (bus_.send(frame)) {
    ++counters_.send_errors;
  } else {
    ++counters_.frames_sent;
  }
}

void Drive::sendEmcy(std::uint16_t code) noexcept {
  if (!commActive()) return;  // EMCY is a pre-operational/operational service
  can::Frame f;
  f.id = static_cast<std::uint32_t>(od_.get(0x1014)) & 0x7FF;
  f.dlc = 8;
  can::putU16(&f.data[0], code);
  f.data[2] = static_cast<std::uint8_t>(od_.get(0x1001));
  // Manufacturer-specific bytes: the CiA 402 state and the following error.
  f.data[3] = static_cast<std::uint8_t>(power_.state());
  can::putU32(&f.data[4], static_cast<std::uint32_t>(od_.get(0x60F4)));
  ++counters_.emcys_sent;
  send(f);
}

void Drive::boot() noexcept {
  nmt_ = NmtState::initialising;
  send(can::Frame::make(0x700 + node_id_, {0x00}));
  nmt_ = NmtState::pre_operational;
  next_heartbeat_ = now_ + od_.get(0x1017) * kNanosPerMilli;
}

void Drive::powerOn(Nanos now) noexcept {
  now_ = last_advance_ = now;
  powered_on_ = true;
  power_.reset();
  power_.initialised();
  demand_ = joint_.positionCounts();
  updateMeasuredObjects();
  boot();
}

void Drive::communicationLost() noexcept {
  const PowerState before = power_.state();
  switch (od_.get(0x6007)) {
    case 1:
      raiseFault(kEmcyCommunication);
      return;
    case 2:
      if (power_.applyControlword(0x0000)) enterState(before);  // disable voltage
      return;
    case 3:
      if (power_.applyControlword(kCwEnableVoltage)) enterState(before);  // quick stop
      return;
    default:
      return;
  }
}

void Drive::enterNmt(NmtState next) noexcept {
  if (next == nmt_) return;
  const NmtState before = nmt_;
  nmt_ = next;
  for (Pdo& p : rpdo_) p.buffered = false;
  for (Pdo& p : tpdo_) {
    p.sync_counter = 0;
    p.sent_once = false;
  }
  if (next == NmtState::stopped) sdo_.reset();
  // CiA 402 0x6007: leaving operational is a loss of the cyclic connection.
  if (before == NmtState::operational) communicationLost();
}

void Drive::resetApplication() noexcept {
  enterNmt(NmtState::initialising);
  od_.restoreDefaults();
  power_.setQuickStopOption(static_cast<std::int16_t>(od_.get(0x605A)));
  power_.reset();
  power_.initialised();
  joint_.resetController();
  active_fault_ = 0;
  following_error_ = false;
  following_error_time_s_ = 0;
  delayed_count_ = 0;
  sdo_.reset();
  rebuildPdos();
  demand_ = segment_from_ = target_ = joint_.positionCounts();
  demand_velocity_ = 0;
  updateMeasuredObjects();
  boot();
}

void Drive::resetCommunication() noexcept {
  enterNmt(NmtState::initialising);
  od_.restoreDefaults(0x1000, 0x1FFF);
  // The error register reports errors still present.
  od_.set(0x1001, 0, errorRegisterFor(active_fault_));
  delayed_count_ = 0;
  sdo_.reset();
  rebuildPdos();
  boot();
}

void Drive::handleNmt(const can::Frame& f) noexcept {
  if (f.dlc < 2) return;
  if (f.data[1] != 0 && f.data[1] != node_id_) return;
  switch (f.data[0]) {
    case kNmtStart:
      enterNmt(NmtState::operational);
      break;
    case kNmtStop:
      enterNmt(NmtState::stopped);
      break;
    case kNmtEnterPreOperational:
      enterNmt(NmtState::pre_operational);
      break;
    case kNmtResetNode:
      resetApplication();
      break;
    case kNmtResetCommunication:
      resetCommunication();
      break;
    default:
      break;  // unknown command specifier: ignored, as CiA 301 asks
  }
}

void Drive::handleSync() noexcept {
  ++counters_.syncs;
  for (Pdo& p : rpdo_) {
    if (p.valid && p.buffered) {
      p.buffered = false;
      applyRpdo(p, p.data.data());
    }
  }
  for (Pdo& p : tpdo_) {
    if (!p.valid || p.transmission > 240 || p.count == 0) continue;
    if (++p.sync_counter >= std::max<std::uint8_t>(1, p.transmission)) {
      p.sync_counter = 0;
      sendTpdo(p, true);
    }
  }
}

void Drive::handleSdo(const can::Frame& f) noexcept {
  ++counters_.sdo_requests;
  SdoData response{};
  if (sdo_.handle(std::span(f.data.data(), std::min<std::size_t>(f.dlc, 8)), now_, response)) {
    can::Frame r;
    r.id = 0x580u + node_id_;
    r.dlc = 8;
    r.data = response;
    send(r);
  }
}

void Drive::handle(const can::Frame& f, Nanos now) noexcept {
  if (!powered_on_) return;
  if (silent_) {
    ++counters_.ignored_while_silent;
    return;
  }
  if (f.error || f.rtr || f.extended) return;
  now_ = std::max(now, last_advance_);
  advanceTo(now_);
  if (f.id == 0x000) {
    handleNmt(f);
  } else if (f.id == (static_cast<std::uint32_t>(od_.get(0x1005)) & 0x7FF)) {
    if (nmt_ == NmtState::operational) handleSync();
  } else if (f.id == 0x600u + node_id_) {
    if (commActive()) handleSdo(f);
  } else if (nmt_ == NmtState::operational) {
    for (Pdo& p : rpdo_) {
      if (!p.valid || p.cob_id != f.id || p.count == 0) continue;
      ++counters_.rpdos;
      if (f.dlc < p.bytes) {
        ++counters_.rpdo_length_errors;
        sendEmcy(kEmcyPdoLength);
        return;
      }
      if (p.transmission <= 240) {
        std::copy(f.data.begin(), f.data.end(), p.data.begin());
        p.buffered = true;
      } else {
        applyRpdo(p, f.data.data());
      }
      return;
    }
  }
}

void Drive::step(Nanos now) noexcept {
  if (!powered_on_) return;
  now_ = std::max(now, last_advance_);
  advanceTo(now_);
  if (silent_) return;
  SdoData abort{};
  if (sdo_.poll(now_, abort)) {
    can::Frame r;
    r.id = 0x580u + node_id_;
    r.dlc = 8;
    r.data = abort;
    send(r);
  }
  const Nanos heartbeat = od_.get(0x1017) * kNanosPerMilli;
  if (heartbeat > 0 && now_ >= next_heartbeat_) {
    send(can::Frame::make(0x700 + node_id_, {static_cast<std::uint8_t>(nmt_)}));
    next_heartbeat_ += heartbeat;
    if (next_heartbeat_ <= now_) next_heartbeat_ = now_ + heartbeat;
  }
  if (nmt_ == NmtState::operational) serviceEventTpdos();
  std::size_t sent = 0;
  while (sent < delayed_count_ && delayed_[sent].due <= now_) {
    ++counters_.tpdos_sent;
    send(delayed_[sent].frame);
    ++sent;
  }
  if (sent > 0) {
    std::move(delayed_.begin() + static_cast<std::ptrdiff_t>(sent),
              delayed_.begin() + static_cast<std::ptrdiff_t>(delayed_count_), delayed_.begin());
    delayed_count_ -= sent;
  }
}

}  // namespace tt::drive_sim
