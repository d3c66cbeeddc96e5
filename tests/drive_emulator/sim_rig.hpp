// A deterministic test rig: emulated drives and a test master on one SimBus
// driven by a ManualClock. The drives handle frames synchronously (in the
// master's send), so every answer is in the master's queue when send returns.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <vector>

#include "tt/can/sim_bus.hpp"
#include "tt/drive_sim/emulator.hpp"

namespace tt::drive_sim::testing {

inline EmulatorConfig defaultDrives(int count) {
  EmulatorConfig c;
  for (int n = 1; n <= count; ++n) {
    DriveConfig d;
    d.node_id = static_cast<std::uint8_t>(n);
    c.drives.push_back(d);
  }
  return c;
}

class SimRig {
 public:
  explicit SimRig(const EmulatorConfig& config)
      : bus_(can::SimBus::Options{4096, &clock_}),
        master_(bus_.connect("master")),
        drives_(bus_.connect("drives")),
        emulator_(config, *drives_) {
    drives_->setHandler([this](const can::Frame& f) { emulator_.handle(f, f.timestamp); });
    emulator_.powerOn(clock_.now());
  }

  DriveEmulator& emulator() { return emulator_; }
  Drive& drive(std::uint8_t node) { return *emulator_.find(node); }
  Nanos now() const { return clock_.now(); }

  void send(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
    ASSERT_FALSE(master_->send(can::Frame::make(id, bytes)));
  }
  void sendFrame(const can::Frame& f) { ASSERT_FALSE(master_->send(f)); }

  /// Every frame the drives sent since the last drain.
  std::vector<can::Frame> drain() {
    std::vector<can::Frame> out;
    can::Frame f;
    while (!master_->receive(f, 0)) out.push_back(f);
    return out;
  }

  /// Discards what the drives sent; returns how many frames (no allocation).
  std::size_t drainCount() {
    std::size_t n = 0;
    can::Frame f;
    while (!master_->receive(f, 0)) ++n;
    return n;
  }

  /// Moves time on and lets the drives step (heartbeats, dynamics).
  void advance(Nanos dt, Nanos step = kNanosPerMilli) {
    const Nanos end = clock_.now() + dt;
    while (clock_.now() < end) {
      clock_.set(std::min(end, clock_.now() + step));
      emulator_.step(clock_.now());
    }
  }

  /// One SDO request and its answer (nullopt when none came).
  std::optional<std::array<std::uint8_t, 8>> sdo(std::uint8_t node,
                                                 std::array<std::uint8_t, 8> request) {
    can::Frame f;
    f.id = 0x600u + node;
    f.dlc = 8;
    f.data = request;
    drain();
    sendFrame(f);
    for (const can::Frame& r : drain()) {
      if (r.id == 0x580u + node) return r.data;
    }
    return std::nullopt;
  }

  /// Expedited download; returns the abort code (0 = success).
  std::uint32_t write(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::int64_t value,
                      int size) {
    const auto cmd = static_cast<std::uint8_t>(0x23 | ((4 - size) << 2));
    std::array<std::uint8_t, 8> req{cmd, static_cast<std::uint8_t>(index),
                                    static_cast<std::uint8_t>(index >> 8), sub};
    for (int i = 0; i < size; ++i) req[4 + i] = static_cast<std::uint8_t>(value >> (8 * i));
    const auto r = sdo(node, req);
    if (!r) return 0xFFFFFFFF;
    if ((*r)[0] == 0x60) return 0;
    return abortCode(*r);
  }

  /// Expedited upload of a value of up to 4 bytes (sign-extended from `size`).
  std::int64_t read(std::uint8_t node, std::uint16_t index, std::uint8_t sub, int size) {
    const auto r = sdo(node, {0x40, static_cast<std::uint8_t>(index),
                              static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0, 0});
    EXPECT_TRUE(r.has_value());
    if (!r) return 0;
    EXPECT_EQ((*r)[0] & 0xE3, 0x43) << "not an expedited upload response";
    std::uint64_t u = 0;
    for (int i = 0; i < size; ++i) u |= static_cast<std::uint64_t>((*r)[4 + i]) << (8 * i);
    const int shift = 64 - 8 * size;
    return static_cast<std::int64_t>(u << shift) >> shift;
  }

  static std::uint32_t abortCode(const std::array<std::uint8_t, 8>& r) {
    return r[0] != 0x80 ? 0
                        : static_cast<std::uint32_t>(r[4] | (r[5] << 8) | (r[6] << 16) |
                                                     (static_cast<std::uint32_t>(r[7]) << 24));
  }

  /// The motion node's start-up sequence (motion_node/canopen drive_setup):
  /// PDO1 mappings, synchronous; CSP; 3 ms interpolation; heartbeat.
  void configureCsp(std::uint8_t node, std::uint16_t heartbeat_ms = 20) {
    ASSERT_EQ(write(node, 0x1017, 0, heartbeat_ms, 2), 0u);
    for (const auto& [comm, map, cob, a, b] :
         {std::tuple{0x1400, 0x1600, 0x200u, 0x60400010u, 0x607A0020u},
          std::tuple{0x1800, 0x1A00, 0x180u, 0x60410010u, 0x60640020u}}) {
      const auto c = static_cast<std::uint16_t>(comm);
      const auto m = static_cast<std::uint16_t>(map);
      ASSERT_EQ(write(node, c, 1, 0x80000000u | (cob + node), 4), 0u);
      ASSERT_EQ(write(node, m, 0, 0, 1), 0u);
      ASSERT_EQ(write(node, m, 1, a, 4), 0u);
      ASSERT_EQ(write(node, m, 2, b, 4), 0u);
      ASSERT_EQ(write(node, m, 0, 2, 1), 0u);
      ASSERT_EQ(write(node, c, 2, 1, 1), 0u);
      ASSERT_EQ(write(node, c, 1, cob + node, 4), 0u);
    }
    ASSERT_EQ(write(node, 0x6060, 0, 8, 1), 0u);
    ASSERT_EQ(read(node, 0x6061, 0, 1), 8);
    ASSERT_EQ(write(node, 0x60C2, 1, 3, 1), 0u);
    ASSERT_EQ(write(node, 0x60C2, 2, -3, 1), 0u);
  }

  /// One servo cycle: SYNC, then one RPDO1 per node, then 3 ms pass.
  /// Returns the frames the drives sent during the cycle.
  std::vector<can::Frame> cycle(const std::vector<std::pair<std::uint8_t, std::int32_t>>& targets,
                                std::uint16_t controlword) {
    drain();
    send(0x080, {});
    for (const auto& [node, target] : targets) {
      can::Frame r;
      r.id = 0x200u + node;
      r.dlc = 6;
      can::putU16(&r.data[0], controlword);
      can::putU32(&r.data[2], static_cast<std::uint32_t>(target));
      sendFrame(r);
    }
    std::vector<can::Frame> out = drain();
    advance(3 * kNanosPerMilli);
    for (const can::Frame& f : drain()) out.push_back(f);
    return out;
  }

  static std::optional<can::Frame> find(const std::vector<can::Frame>& frames, std::uint32_t id) {
    for (const can::Frame& f : frames)
      if (f.id == id) return f;
    return std::nullopt;
  }

 private:
  ManualClock clock_{0};  // first: the bus stamps frames with it
  can::SimBus bus_;
  std::unique_ptr<can::SimBusEndpoint> master_;
  std::unique_ptr<can::SimBusEndpoint> drives_;
  DriveEmulator emulator_;
};

}  // namespace tt::drive_sim::testing
