// One or more emulated drives on a SimBus, driven frame by frame as the
// motion node's CANopen master drives them: NMT, SDO, PDO mapping, the CiA 402
// start-up, CSP streaming, faults and EMCY.
#include "tt/drive_sim/drive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_rig.hpp"

namespace tt::drive_sim {
namespace {

using testing::defaultDrives;
using testing::SimRig;

std::uint16_t statuswordOf(const can::Frame& tpdo) {
  return can::getU16(&tpdo.data[0]);
}
std::int32_t positionOf(const can::Frame& tpdo) {
  return static_cast<std::int32_t>(can::getU32(&tpdo.data[2]));
}

/// Configures, starts and enables `nodes` drives; returns their positions.
std::vector<std::int32_t> enableAll(SimRig& rig, int nodes) {
  std::vector<std::int32_t> hold;
  for (int n = 1; n <= nodes; ++n) {
    rig.configureCsp(static_cast<std::uint8_t>(n));
    hold.push_back(static_cast<std::int32_t>(rig.read(static_cast<std::uint8_t>(n), 0x6064, 0, 4)));
  }
  rig.send(0x000, {0x01, 0x00});
  auto targets = [&] {
    std::vector<std::pair<std::uint8_t, std::int32_t>> t;
    for (int n = 1; n <= nodes; ++n) t.emplace_back(static_cast<std::uint8_t>(n), hold[n - 1]);
    return t;
  };
  for (std::uint16_t cw : {0x06, 0x07, 0x0F, 0x0F}) rig.cycle(targets(), cw);
  return hold;
}

TEST(Drive, BootsIntoPreOperationalWithABootUpMessage) {
  SimRig rig(defaultDrives(3));
  const auto frames = rig.drain();
  ASSERT_EQ(frames.size(), 3u);
  for (std::uint8_t n = 1; n <= 3; ++n) {
    EXPECT_EQ(frames[n - 1], can::Frame::make(0x700u + n, {0x00}));
    EXPECT_EQ(rig.drive(n).nmtState(), NmtState::pre_operational);
    EXPECT_EQ(rig.drive(n).powerState(), PowerState::switch_on_disabled);
  }
}

TEST(Drive, AnswersSdoWithItsIdentity) {
  SimRig rig(defaultDrives(2));
  EXPECT_EQ(rig.read(1, 0x1000, 0, 4), 0x00020192);
  EXPECT_EQ(rig.read(2, 0x1018, 4, 4), 2);  // serial number = node id
  EXPECT_EQ(rig.read(2, 0x1014, 0, 4), 0x82);
  EXPECT_EQ(rig.read(1, 0x6502, 0, 4), 0x80);             // CSP supported
  EXPECT_EQ(rig.write(1, 0x6060, 0, 1, 1), 0x06090030u);  // profile position: not offered
  EXPECT_EQ(rig.write(1, 0x6041, 0, 0, 2), 0x06010002u);
  EXPECT_EQ(rig.write(1, 0x60C2, 2, 0, 1), 0x06090031u);
  // Interpolation period 3 ms, and the default device name by segmented upload.
  EXPECT_EQ(rig.write(1, 0x60C2, 1, 3, 1), 0u);
  EXPECT_EQ(rig.read(1, 0x60C2, 1, 1), 3);
  const auto init = rig.sdo(1, {0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0});
  ASSERT_TRUE(init);
  EXPECT_EQ((*init)[0], 0x41);
  EXPECT_EQ((*init)[4], 17);  // "tt drive emulator"
}

TEST(Drive, NmtStatesHeartbeatAndResets) {
  SimRig rig(defaultDrives(2));
  rig.drain();
  ASSERT_EQ(rig.write(1, 0x1017, 0, 10, 2), 0u);
  rig.drain();
  rig.advance(fromMillis(50));
  auto frames = rig.drain();
  int beats = 0;
  for (const auto& f : frames) {
    if (f.id == 0x701) {
      ++beats;
      EXPECT_EQ(f.data[0], 0x7F);  // pre-operational
    }
    EXPECT_NE(f.id, 0x702u);  // node 2 has no heartbeat configured
  }
  EXPECT_EQ(beats, 5);

  rig.send(0x000, {0x01, 0x01});  // start node 1 only
  EXPECT_EQ(rig.drive(1).nmtState(), NmtState::operational);
  EXPECT_EQ(rig.drive(2).nmtState(), NmtState::pre_operational);
  rig.advance(fromMillis(10));
  frames = rig.drain();
  ASSERT_TRUE(SimRig::find(frames, 0x701));
  EXPECT_EQ(SimRig::find(frames, 0x701)->data[0], 0x05);

  rig.send(0x000, {0x02, 0x00});  // stop all
  EXPECT_EQ(rig.drive(2).nmtState(), NmtState::stopped);
  EXPECT_FALSE(rig.sdo(2, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));  // no SDO when stopped
  rig.send(0x000, {0x80, 0x00});
  EXPECT_EQ(rig.drive(2).nmtState(), NmtState::pre_operational);

  rig.drain();
  rig.send(0x000, {0x82, 0x01});  // reset communication: 0x1017 back to 0
  frames = rig.drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], can::Frame::make(0x701, {0x00}));
  EXPECT_EQ(rig.read(1, 0x1017, 0, 2), 0);

  ASSERT_EQ(rig.write(2, 0x2000, 0, 0x41, 1), 0u);  // a label 'A' (application area)
  rig.send(0x000, {0x81, 0x02});                    // reset node: everything back
  EXPECT_EQ(rig.read(2, 0x6060, 0, 1), 0);
  const auto label = rig.sdo(2, {0x40, 0x00, 0x20, 0x00, 0, 0, 0, 0});
  ASSERT_TRUE(label);
  EXPECT_EQ((*label)[0], 0x41);  // empty string: segmented, size 0
  EXPECT_EQ((*label)[4], 0);
  rig.send(0x000, {0x07, 0x00});  // unknown command: ignored
  EXPECT_EQ(rig.drive(1).nmtState(), NmtState::pre_operational);
}

TEST(Drive, PdoMappingFollowsTheRulesOfCiA301) {
  SimRig rig(defaultDrives(1));
  // The mapping of a valid PDO cannot change.
  EXPECT_EQ(rig.write(1, 0x1A00, 0, 0, 1), 0x08000022u);
  ASSERT_EQ(rig.write(1, 0x1800, 1, 0x80000181u, 4), 0u);
  // Entries only while sub-index 0 is 0.
  EXPECT_EQ(rig.write(1, 0x1A00, 1, 0x60410010u, 4), 0x08000022u);
  ASSERT_EQ(rig.write(1, 0x1A00, 0, 0, 1), 0u);
  EXPECT_EQ(rig.write(1, 0x1A00, 1, 0x60400010u, 4), 0x06040041u);  // controlword is rx only
  EXPECT_EQ(rig.write(1, 0x1A00, 1, 0x60410020u, 4), 0x06040041u);  // wrong length
  EXPECT_EQ(rig.write(1, 0x1A00, 1, 0x12340010u, 4), 0x06020000u);  // no such object
  for (std::uint8_t s = 1; s <= 3; ++s) ASSERT_EQ(rig.write(1, 0x1A00, s, 0x60640020u, 4), 0u);
  EXPECT_EQ(rig.write(1, 0x1A00, 0, 3, 1), 0x06040042u);  // 96 bits > 64
  EXPECT_EQ(rig.write(1, 0x1A00, 0, 9, 1), 0x06090031u);
  // A restricted identifier, an extended one, and a change while valid.
  EXPECT_EQ(rig.write(1, 0x1800, 1, 0x00000701u, 4), 0x06090030u);
  EXPECT_EQ(rig.write(1, 0x1800, 1, 0x20000181u, 4), 0x06090030u);
  ASSERT_EQ(rig.write(1, 0x1A00, 0, 2, 1), 0u);
  ASSERT_EQ(rig.write(1, 0x1800, 1, 0x181u, 4), 0u);
  EXPECT_EQ(rig.write(1, 0x1800, 1, 0x281u, 4), 0x06090030u);
  EXPECT_EQ(rig.write(1, 0x1800, 2, 250, 1), 0x06090030u);  // RTR-only types not offered
}

TEST(Drive, RemappedTpdoCarriesTheNewObjects) {
  SimRig rig(defaultDrives(1));
  ASSERT_EQ(rig.write(1, 0x1800, 1, 0x80000181u, 4), 0u);
  ASSERT_EQ(rig.write(1, 0x1A00, 0, 0, 1), 0u);
  ASSERT_EQ(rig.write(1, 0x1A00, 1, 0x60410010u, 4), 0u);
  ASSERT_EQ(rig.write(1, 0x1A00, 2, 0x60610008u, 4), 0u);
  ASSERT_EQ(rig.write(1, 0x1A00, 3, 0x10010008u, 4), 0u);
  ASSERT_EQ(rig.write(1, 0x1A00, 0, 3, 1), 0u);
  ASSERT_EQ(rig.write(1, 0x1800, 2, 2, 1), 0u);  // every second SYNC
  ASSERT_EQ(rig.write(1, 0x1800, 1, 0x181u, 4), 0u);
  ASSERT_EQ(rig.write(1, 0x6060, 0, 8, 1), 0u);
  rig.send(0x000, {0x01, 0x00});
  int tpdos = 0;
  for (int k = 0; k < 6; ++k) {
    const auto frames = rig.cycle({}, 0);
    if (const auto t = SimRig::find(frames, 0x181)) {
      ++tpdos;
      EXPECT_EQ(t->dlc, 4);
      EXPECT_EQ(statuswordOf(*t) & 0x4F, 0x40);  // switch on disabled
      EXPECT_EQ(t->data[2], 8);                  // mode display
      EXPECT_EQ(t->data[3], 0);                  // error register
    }
  }
  EXPECT_EQ(tpdos, 3);
}

TEST(Drive, StartsUpToOperationEnabledThroughTheStatewordSequence) {
  SimRig rig(defaultDrives(7));
  for (std::uint8_t n = 1; n <= 7; ++n) rig.configureCsp(n);
  rig.send(0x000, {0x01, 0x00});
  std::vector<std::pair<std::uint8_t, std::int32_t>> hold;
  for (std::uint8_t n = 1; n <= 7; ++n) hold.emplace_back(n, 0);
  // Synchronous RPDOs take effect at the next SYNC: each TPDO shows the
  // state the previous cycle's controlword asked for.
  const std::vector<std::pair<std::uint16_t, std::uint16_t>> steps = {
      {0x06, 0x40}, {0x07, 0x21}, {0x0F, 0x23}, {0x0F, 0x27}};
  for (const auto& [cw, expected_before] : steps) {
    const auto frames = rig.cycle(hold, cw);
    for (std::uint8_t n = 1; n <= 7; ++n) {
      const auto t = SimRig::find(frames, 0x180u + n);
      ASSERT_TRUE(t) << "node " << int(n);
      EXPECT_EQ(statuswordOf(*t) & 0x6F, expected_before & 0x6F) << "node " << int(n);
    }
  }
  for (std::uint8_t n = 1; n <= 7; ++n) {
    EXPECT_EQ(rig.drive(n).powerState(), PowerState::operation_enabled);
    EXPECT_TRUE(rig.drive(n).statusword() & kSwDriveFollowsTarget);
  }
}

TEST(Drive, CspFollowsAStreamedTrajectory) {
  SimRig rig(defaultDrives(2));
  const auto hold = enableAll(rig, 2);
  const double k = countsPerJointRad(JointParams{});
  // The motion node's test trajectory: q0 + A (1 - cos(2 pi t / T)) / 2.
  const double amplitude = 0.2;
  const double period = 1.0;
  double worst_rad = 0;
  std::int32_t last_target = hold[0];
  for (int c = 0; c < 667; ++c) {  // 2 s
    const double t = c * 0.003;
    const double q = amplitude * (1 - std::cos(2 * std::numbers::pi * t / period)) / 2;
    const auto target = static_cast<std::int32_t>(hold[0] + std::lround(q * k));
    const auto frames = rig.cycle({{1, target}, {2, hold[1]}}, 0x0F);
    const auto t1 = SimRig::find(frames, 0x181);
    ASSERT_TRUE(t1);
    // The TPDO at this SYNC reports the position when the previous target
    // was due (RPDO applied at SYNC, reached one interpolation period later).
    if (c > 2) worst_rad = std::max(worst_rad, std::abs(positionOf(*t1) - last_target) / k);
    last_target = target;
    ASSERT_EQ(statuswordOf(*t1) & 0x6F, 0x27) << "cycle " << c;
    EXPECT_EQ(positionOf(*SimRig::find(frames, 0x182)), hold[1]);
  }
  // Peak speed 0.63 rad/s: the drive lags its targets by well under a mrad.
  EXPECT_LT(worst_rad, 2e-3);
  EXPECT_GT(worst_rad, 1e-6);  // it does move, and with a lag
}

TEST(Drive, FollowingErrorFaultSendsEmcyAndFaultResetClearsIt) {
  SimRig rig(defaultDrives(1));
  const auto hold = enableAll(rig, 1);
  ASSERT_EQ(rig.write(1, 0x6065, 0, 500, 4), 0u);  // window 500 counts
  ASSERT_EQ(rig.write(1, 0x6066, 0, 3, 2), 0u);
  // A jump of 0.5 rad in one cycle cannot be followed.
  std::vector<can::Frame> all;
  for (int c = 0; c < 10; ++c) {
    for (const auto& f : rig.cycle({{1, hold[0] + 130000}}, 0x0F)) all.push_back(f);
  }
  const auto emcy = SimRig::find(all, 0x081);
  ASSERT_TRUE(emcy);
  EXPECT_EQ(can::getU16(&emcy->data[0]), kEmcyFollowingError);
  EXPECT_EQ(emcy->data[2], 0x21);  // generic + device profile specific
  // The fault reaction ramps to rest, then the drive sits in fault.
  rig.cycle({{1, hold[0]}}, 0x0F);
  rig.advance(fromMillis(200));
  EXPECT_EQ(rig.drive(1).powerState(), PowerState::fault);
  EXPECT_EQ(static_cast<std::uint16_t>(rig.read(1, 0x603F, 0, 2)), kEmcyFollowingError);
  EXPECT_EQ(rig.read(1, 0x1001, 0, 1), 0x21);
  EXPECT_EQ(rig.read(1, 0x1003, 1, 4), kEmcyFollowingError);
  EXPECT_EQ(rig.read(1, 0x1003, 0, 1), 1);
  EXPECT_NEAR(rig.drive(1).joint().jointVelocity(), 0.0, 1e-9);  // brake holds

  // Fault reset: rising edge of bit 7, then EMCY "no error".
  rig.cycle({{1, hold[0]}}, 0x00);
  auto frames = rig.cycle({{1, hold[0]}}, 0x80);
  frames = rig.cycle({{1, hold[0]}}, 0x80);
  const auto cleared = SimRig::find(frames, 0x081);
  ASSERT_TRUE(cleared);
  EXPECT_EQ(can::getU16(&cleared->data[0]), 0);
  EXPECT_EQ(cleared->data[2], 0);
  EXPECT_EQ(rig.drive(1).powerState(), PowerState::switch_on_disabled);
}

TEST(Drive, QuickStopRampsToRestThenDisables) {
  SimRig rig(defaultDrives(1));
  const auto hold = enableAll(rig, 1);
  const double k = countsPerJointRad(JointParams{});
  const double decel = static_cast<double>(rig.read(1, 0x6085, 0, 4));  // counts/s^2
  // Move at 1 rad/s, then quick stop.
  std::int32_t target = hold[0];
  const auto step = static_cast<std::int32_t>(std::lround(1.0 * k * 0.003));
  for (int c = 0; c < 200; ++c) {
    target += step;
    rig.cycle({{1, target}}, 0x0F);
  }
  rig.cycle({{1, target}}, 0x02);  // quick stop, applied at the next SYNC
  rig.send(0x080, {});
  ASSERT_EQ(rig.drive(1).powerState(), PowerState::quick_stop_active);
  const double v0 = rig.drive(1).joint().velocityCountsPerS();
  const double x0 = rig.drive(1).joint().positionCounts();
  EXPECT_NEAR(v0, 1.0 * k, 0.05 * k);
  rig.advance(fromSeconds(2 * v0 / decel + 0.1));
  EXPECT_EQ(rig.drive(1).powerState(), PowerState::switch_on_disabled);  // option code 2
  // A constant deceleration ramp from v0 covers v0^2 / (2 a).
  const double travelled = rig.drive(1).joint().positionCounts() - x0;
  const double expected = v0 * v0 / (2 * decel);
  EXPECT_NEAR(travelled, expected, 0.05 * expected);
  EXPECT_EQ(rig.drive(1).joint().jointVelocity(), 0.0);
}

TEST(Drive, LeavingOperationalWhileEnabledQuickStops) {
  SimRig rig(defaultDrives(1));
  enableAll(rig, 1);
  rig.send(0x000, {0x80, 0x01});  // NMT pre-operational: the cyclic link is gone
  rig.advance(fromMillis(20));
  EXPECT_EQ(rig.drive(1).powerState(), PowerState::switch_on_disabled);  // 0x6007 = 3
}

TEST(Drive, ShortRpdoIsRejectedWithEmcy) {
  SimRig rig(defaultDrives(1));
  rig.configureCsp(1);
  rig.send(0x000, {0x01, 0x00});
  rig.drain();
  rig.send(0x201, {0x0F, 0x00, 0x01});  // 3 of 6 bytes
  const auto frames = rig.drain();
  const auto emcy = SimRig::find(frames, 0x081);
  ASSERT_TRUE(emcy);
  EXPECT_EQ(can::getU16(&emcy->data[0]), kEmcyPdoLength);
  EXPECT_EQ(rig.drive(1).counters().rpdo_length_errors, 1u);
  EXPECT_EQ(rig.drive(1).powerState(), PowerState::switch_on_disabled);
}

TEST(Drive, OverloadTripsOverCurrent) {
  EmulatorConfig config = defaultDrives(1);
  config.drives[0].joint.i2t_limit_a2s = 0.05;
  config.drives[0].following_error_window = 0xFFFFFFFFu;  // let the current do it
  SimRig rig(config);
  const auto hold = enableAll(rig, 1);
  std::vector<can::Frame> all;
  for (int c = 0; c < 100; ++c) {
    for (const auto& f : rig.cycle({{1, hold[0] + 2000000}}, 0x0F)) all.push_back(f);
  }
  const auto emcy = SimRig::find(all, 0x081);
  ASSERT_TRUE(emcy);
  EXPECT_EQ(can::getU16(&emcy->data[0]), kEmcyOverCurrent);
  EXPECT_EQ(emcy->data[2], 0x03);  // generic + current
}

TEST(Drive, IgnoresFramesItCannotUse) {
  SimRig rig(defaultDrives(1));
  rig.drain();
  can::Frame ext = can::Frame::make(0x601, {0x40, 0x00, 0x10, 0x00});
  ext.extended = true;
  rig.sendFrame(ext);
  rig.send(0x000, {0x01});              // NMT too short
  rig.send(0x601, {});                  // SDO without data
  rig.send(0x201, {1, 2, 3, 4, 5, 6});  // RPDO before operational
  EXPECT_TRUE(rig.drain().empty());
  EXPECT_EQ(rig.drive(1).nmtState(), NmtState::pre_operational);
}

TEST(Drive, ErrorRegisterBitsFollowTheCodeFamily) {
  EXPECT_EQ(errorRegisterFor(0x0000), 0x00);
  EXPECT_EQ(errorRegisterFor(0x1000), 0x01);
  EXPECT_EQ(errorRegisterFor(0x2310), 0x03);
  EXPECT_EQ(errorRegisterFor(0x3210), 0x05);
  EXPECT_EQ(errorRegisterFor(0x4310), 0x09);
  EXPECT_EQ(errorRegisterFor(0x8130), 0x11);
  EXPECT_EQ(errorRegisterFor(0x8611), 0x21);
}

}  // namespace
}  // namespace tt::drive_sim
