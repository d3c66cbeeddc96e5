// The emulator as a whole: the shipped configuration, configuration errors,
// fault injection from the schedule and from flags, the queued (poll) mode.
#include "tt/drive_sim/emulator.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim_rig.hpp"
#include "tt/drive_sim/emulator_config.hpp"

namespace tt::drive_sim {
namespace {

using testing::defaultDrives;
using testing::SimRig;

const std::string kConfig = std::string(TT_CONFIG_DIR) + "/drive_emulator.yaml";

TEST(EmulatorConfig, ShippedConfigMatchesCanYamlAndTheReadyPosture) {
  const EmulatorConfig c = loadEmulatorConfig(kConfig);
  ASSERT_EQ(c.drives.size(), 7u);
  EXPECT_EQ(c.interface, "vcan0");
  EXPECT_TRUE(c.faults.empty());
  // can.yaml: 100:1, 16384 counts per motor turn; robot.yaml's ready posture,
  // read here with yaml-cpp directly.
  const YAML::Node joints =
      YAML::LoadFile(std::string(TT_CONFIG_DIR) + "/robot.yaml")["robot"]["joints"];
  ASSERT_EQ(joints.size(), 7u);
  std::vector<double> ready;
  for (const auto& j : joints) ready.push_back(j["ready"].as<double>());
  for (std::size_t i = 0; i < 7; ++i) {
    const DriveConfig& d = c.drives[i];
    EXPECT_EQ(d.node_id, i + 1);
    EXPECT_DOUBLE_EQ(d.joint.gear_ratio, 100.0);
    EXPECT_EQ(d.joint.counts_per_rev, 16384);
    EXPECT_NEAR(d.initial_joint_angle_rad, ready[i], 1e-12);
    const double k = 100.0 * 16384.0 / (2.0 * std::numbers::pi);
    EXPECT_EQ(d.following_error_window, static_cast<std::uint32_t>(std::llround(0.15 * k)));
  }
  EXPECT_DOUBLE_EQ(c.drives[0].joint.load_inertia_kgm2, 0.30);  // override
  EXPECT_DOUBLE_EQ(c.drives[6].joint.peak_current_a, 6.0);
  EXPECT_DOUBLE_EQ(c.drives[6].joint.rated_current_a, 3.0);  // default kept
  // Built into drives, they report the posture as the master computes counts.
  can::SimBus bus;
  auto ep = bus.connect();
  DriveEmulator emu(c, *ep);
  const double k = 100.0 * 16384.0 / (2.0 * std::numbers::pi);
  EXPECT_NEAR(emu.at(3).joint().positionCounts(), std::lround(ready[3] * k), 1.0);
}

TEST(EmulatorConfig, ShippedDrivesFollowTheTestTrajectoryOnTheirCompliantGears) {
  const EmulatorConfig c = loadEmulatorConfig(kConfig);
  ASSERT_GT(c.drives[0].joint.torsional_stiffness_nm_per_rad, 0.0);
  SimRig rig(c);
  std::vector<std::int32_t> hold;
  for (std::uint8_t n = 1; n <= 7; ++n) {
    rig.configureCsp(n);
    hold.push_back(static_cast<std::int32_t>(rig.read(n, 0x6064, 0, 4)));
  }
  rig.send(0x000, {0x01, 0x00});
  auto targets = [&](double q) {
    std::vector<std::pair<std::uint8_t, std::int32_t>> t;
    for (std::uint8_t n = 1; n <= 7; ++n) {
      const double k = countsPerJointRad(c.drives[n - 1].joint);
      t.emplace_back(n, hold[n - 1] + static_cast<std::int32_t>(std::lround(q * k)));
    }
    return t;
  };
  for (std::uint16_t cw : {0x06, 0x07, 0x0F, 0x0F}) rig.cycle(targets(0), cw);
  // can.yaml's test trajectory: every joint q0 + 0.2 (1 - cos(2 pi t)) / 2 for 2 s.
  std::vector<double> worst(7, 0.0);
  std::vector<std::pair<std::uint8_t, std::int32_t>> previous = targets(0);
  for (int cycle = 0; cycle < 667; ++cycle) {
    const double q = 0.2 * (1 - std::cos(2 * std::numbers::pi * cycle * 0.003)) / 2;
    const auto now = targets(q);
    const auto frames = rig.cycle(now, 0x0F);
    for (std::uint8_t n = 1; n <= 7; ++n) {
      const auto t = SimRig::find(frames, 0x180u + n);
      ASSERT_TRUE(t);
      ASSERT_EQ(can::getU16(&t->data[0]) & 0x6F, 0x27) << "node " << int(n) << " cycle " << cycle;
      const double k = countsPerJointRad(c.drives[n - 1].joint);
      const auto pos = static_cast<std::int32_t>(can::getU32(&t->data[2]));
      if (cycle > 2) {
        worst[n - 1] = std::max(worst[n - 1], std::abs(pos - previous[n - 1].second) / k);
      }
    }
    previous = now;
  }
  for (std::uint8_t n = 1; n <= 7; ++n) {
    EXPECT_LT(worst[n - 1], 2e-3) << "node " << int(n);  // rad, motor side
    // The link itself lags the motor by the flexspline's twist only.
    EXPECT_LT(std::abs(rig.drive(n).joint().twist()), 1e-3) << "node " << int(n);
    EXPECT_EQ(rig.drive(n).counters().emcys_sent, 0u);
  }
}

class ConfigErrors : public ::testing::Test {
 protected:
  std::string write(const std::string& from, const std::string& to) {
    std::ifstream in(kConfig);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
    const std::string path = std::string(TT_CONFIG_DIR) + "/../build/drive_emulator_test_" +
                             std::to_string(counter_++) + ".yaml";
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    std::ofstream(path) << text;
    paths_.push_back(path);
    return path;
  }
  ~ConfigErrors() override {
    for (const auto& p : paths_) std::filesystem::remove(p);
  }
  std::string errorOf(const std::string& path) {
    try {
      loadEmulatorConfig(path);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  }
  static inline int counter_ = 0;
  std::vector<std::string> paths_;
};

TEST_F(ConfigErrors, NameFileKeyAndValue) {
  // can_config is relative to the file's folder: point it back to config/.
  auto fix = [](std::string s) { return s; };
  const std::string can = "can_config: " + std::string(TT_CONFIG_DIR) + "/can.yaml";
  const std::string robot = "initial_posture_file: " + std::string(TT_CONFIG_DIR) + "/robot.yaml";
  auto variant = [&](const std::string& from, const std::string& to) {
    std::string p = write(from, to);
    std::ifstream in(p);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("can_config: can.yaml"), 20, can);
    text.replace(text.find("initial_posture_file: robot.yaml"), 32, robot);
    std::ofstream(p) << text;
    return fix(p);
  };
  const std::string ok = variant("faults: []", "faults: []");
  EXPECT_EQ(errorOf(ok), "");

  std::string e = errorOf(variant("peak_current_a: 9.0", "peak_current_a: 2.0"));
  EXPECT_NE(e.find("drive_emulator.drive.peak_current_a"), std::string::npos) << e;
  EXPECT_NE(e.find("rated_current_a"), std::string::npos) << e;

  e = errorOf(variant("substep_s: 1.0e-4", "substep_s: 1.0e-4\n    typo_key: 1"));
  EXPECT_NE(e.find("typo_key"), std::string::npos) << e;

  e = errorOf(variant("nodes: []", "nodes: [1, 9]"));
  EXPECT_NE(e.find("node 9"), std::string::npos) << e;

  e = errorOf(variant("faults: []", "faults: [{kind: melt, node: 1, at_s: 1}]"));
  EXPECT_NE(e.find("melt"), std::string::npos) << e;

  e = errorOf(variant("faults: []", "faults: [{kind: tpdo_delay, node: 1, at_s: 1}]"));
  EXPECT_NE(e.find("delay_us"), std::string::npos) << e;

  e = errorOf(variant("velocity_bandwidth_hz: 80.0", "velocity_bandwidth_hz: 20.0"));
  EXPECT_NE(e.find("velocity_bandwidth_hz"), std::string::npos) << e;

  EXPECT_NE(errorOf("/nonexistent/drive_emulator.yaml").find("cannot open"), std::string::npos);
}

TEST(FaultFlag, ParsesKeyValueLists) {
  FaultInjection f = parseFaultFlag("kind=tpdo_delay,node=3,at_s=1.5,delay_us=4000,duration_s=2");
  EXPECT_EQ(f.kind, FaultKind::tpdo_delay);
  EXPECT_EQ(f.node, 3);
  EXPECT_EQ(f.at, fromSeconds(1.5));
  EXPECT_EQ(f.delay, fromMicros(4000));
  EXPECT_EQ(f.duration, fromSeconds(2));
  f = parseFaultFlag("kind=fault,node=2,at_s=0,code=0x2310");
  EXPECT_EQ(f.kind, FaultKind::fault);
  EXPECT_EQ(f.code, 0x2310);
  EXPECT_THROW(parseFaultFlag("kind=fault,node"), config::ConfigError);
  EXPECT_THROW(parseFaultFlag("kind=fault,node=200,at_s=0"), config::ConfigError);
  EXPECT_THROW(parseFaultFlag("kind=silent,node=1,at_s=0,code=5"), config::ConfigError);
}

TEST(DriveEmulator, RejectsDuplicateNodesAndFaultsOnAbsentNodes) {
  can::SimBus bus;
  auto ep = bus.connect();
  EmulatorConfig c = defaultDrives(2);
  c.drives[1].node_id = 1;
  EXPECT_THROW(DriveEmulator(c, *ep), std::invalid_argument);
  c = defaultDrives(2);
  c.faults.push_back(FaultInjection{5, FaultKind::silent});
  EXPECT_THROW(DriveEmulator(c, *ep), std::invalid_argument);
}

int countId(const std::vector<can::Frame>& frames, std::uint32_t id) {
  int n = 0;
  for (const auto& f : frames) n += f.id == id;
  return n;
}

TEST(DriveEmulator, SilentNodeDropsOffTheBusForItsDuration) {
  EmulatorConfig c = defaultDrives(3);
  c.faults.push_back(FaultInjection{3, FaultKind::silent, fromMillis(100), fromMillis(200), 0, 0});
  SimRig rig(c);
  for (std::uint8_t n = 1; n <= 3; ++n) ASSERT_EQ(rig.write(n, 0x1017, 0, 10, 2), 0u);
  rig.drain();
  rig.advance(fromMillis(95));
  EXPECT_GE(countId(rig.drain(), 0x703), 9);
  rig.advance(fromMillis(10));  // t = 105 ms: silent
  rig.drain();
  rig.advance(fromMillis(150));
  auto frames = rig.drain();
  EXPECT_EQ(countId(frames, 0x703), 0);
  EXPECT_GE(countId(frames, 0x702), 14);
  EXPECT_FALSE(rig.sdo(3, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
  EXPECT_TRUE(rig.drive(3).silent());
  rig.advance(fromMillis(60));  // t = 315 ms: back
  rig.drain();
  rig.advance(fromMillis(50));
  EXPECT_GE(countId(rig.drain(), 0x703), 4);
  EXPECT_TRUE(rig.sdo(3, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
}

TEST(DriveEmulator, TpdoDropAndDelay) {
  EmulatorConfig c = defaultDrives(2);
  c.faults.push_back(FaultInjection{1, FaultKind::tpdo_drop, fromMillis(30), fromMillis(9), 0, 0});
  c.faults.push_back(
      FaultInjection{2, FaultKind::tpdo_delay, fromMillis(30), 0, fromMicros(4500), 0});
  SimRig rig(c);
  rig.send(0x000, {0x01, 0x00});
  std::vector<int> got1;
  std::vector<Nanos> late2;
  for (int k = 0; k < 20; ++k) {
    const Nanos sync_time = rig.now();
    const auto frames = rig.cycle({}, 0);
    got1.push_back(countId(frames, 0x181));
    for (const auto& f : frames)
      if (f.id == 0x182) late2.push_back(f.timestamp - sync_time);
  }
  // Node 1: cycles 10, 11, 12 (t = 30, 33, 36 ms) drop their TPDO.
  for (int k = 0; k < 20; ++k) EXPECT_EQ(got1[k], (k >= 10 && k <= 12) ? 0 : 1) << k;
  EXPECT_EQ(rig.drive(1).counters().tpdos_dropped, 3u);
  // Node 2: from t = 30 ms every TPDO is due 4.5 ms after its SYNC, i.e.
  // 1.5 ms into the next cycle; the rig steps every 1 ms, so it leaves 2 ms
  // after that cycle's SYNC. Cycle 10 itself carries no TPDO of node 2.
  ASSERT_EQ(late2.size(), 19u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(late2[i], 0) << i;
  for (std::size_t i = 10; i < late2.size(); ++i) EXPECT_EQ(late2[i], fromMillis(2)) << i;
}

TEST(DriveEmulator, ScheduledFaultRaisesEmcy) {
  EmulatorConfig c = defaultDrives(2);
  c.faults.push_back(FaultInjection{2, FaultKind::fault, fromMillis(50), 0, 0, 0x4310});
  SimRig rig(c);
  rig.drain();
  rig.advance(fromMillis(49));
  EXPECT_TRUE(rig.drain().empty());
  rig.advance(fromMillis(2));
  const auto frames = rig.drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, 0x082u);
  EXPECT_EQ(can::getU16(&frames[0].data[0]), 0x4310);
  EXPECT_EQ(frames[0].data[2], 0x09);  // generic + temperature
  EXPECT_EQ(rig.drive(2).powerState(), PowerState::fault);
  EXPECT_EQ(rig.drive(1).powerState(), PowerState::switch_on_disabled);
}

// The same script twice in queued mode gives the same frames: the emulator
// has no hidden time or randomness.
std::vector<can::Frame> scriptedRun() {
  ManualClock clock(0);
  can::SimBus bus(can::SimBus::Options{4096, &clock});
  auto master = bus.connect("master");
  auto drives = bus.connect("drives");
  EmulatorConfig c = defaultDrives(3);
  c.faults.push_back(FaultInjection{2, FaultKind::fault, fromMillis(40), 0, 0, 0x2310});
  DriveEmulator emu(c, *drives);
  emu.powerOn(0);
  std::vector<can::Frame> out;
  auto pump = [&] {
    emu.poll(clock.now());
    can::Frame f;
    while (!master->receive(f, 0)) out.push_back(f);
  };
  master->send(can::Frame::make(0x601, {0x2B, 0x17, 0x10, 0x00, 5, 0, 0, 0}));
  master->send(can::Frame::make(0x000, {0x01, 0x00}));
  pump();
  for (int k = 0; k < 30; ++k) {
    master->send(can::Frame::make(0x080, {}));
    pump();
    clock.advance(3 * kNanosPerMilli);
    pump();
  }
  return out;
}

TEST(DriveEmulator, QueuedModeIsDeterministic) {
  const auto a = scriptedRun();
  const auto b = scriptedRun();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << i;
    EXPECT_EQ(a[i].timestamp, b[i].timestamp) << i;
  }
  EXPECT_EQ(countId(a, 0x181), 30);
  EXPECT_EQ(countId(a, 0x701), 1 + 18);  // boot-up, then a heartbeat every 5 ms for 90 ms
  EXPECT_EQ(countId(a, 0x082), 1);       // the injected fault
}

}  // namespace
}  // namespace tt::drive_sim
