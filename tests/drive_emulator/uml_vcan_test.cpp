// drive_emulator as its own process on a real SocketCAN bus: vcan0 inside
// user-mode Linux (DESIGN.md section 9). A shell script in the guest talks to
// it with cansend and records the bus with candump -L; this test checks the
// log. Skipped when user-mode Linux is not installed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "tt/can/candump_log.hpp"
#include "tt/drive_sim/emulator_config.hpp"

namespace {

using tt::can::Frame;
using tt::can::LoggedFrame;

const std::string kSource = std::string(TT_CONFIG_DIR) + "/..";

std::vector<Frame> framesWithId(const std::vector<LoggedFrame>& log, std::uint32_t id) {
  std::vector<Frame> out;
  for (const auto& l : log)
    if (l.frame.id == id) out.push_back(l.frame);
  return out;
}

struct CommandResult {
  int status = -1;
  std::string output;
};

CommandResult run(const std::string& command) {
  CommandResult r;
  std::FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int raw = pclose(p);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

const std::string kUmlRun = kSource + "/scripts/uml_run.sh";

TEST(UmlRun, SkipsWithExitCode77WhenUserModeLinuxIsAbsent) {
  const CommandResult r = run("TT_UML_BIN=/nonexistent/linux.uml " + kUmlRun + " true");
  EXPECT_EQ(r.status, 77);
  EXPECT_NE(r.output.find("SKIP"), std::string::npos) << r.output;
}

TEST(UmlRun, RejectsBadUsage) {
  EXPECT_EQ(run(kUmlRun).status, 2);
  EXPECT_EQ(run(kUmlRun + " --timeout soon true").status, 2);
  EXPECT_EQ(run(kUmlRun + " --frobnicate true").status, 2);
}

TEST(UmlRun, ReturnsTheGuestCommandsStatusAndOutput) {
  const CommandResult r =
      run(kUmlRun +
          " --timeout 240 -- sh -c 'ip -details link show vcan0 | grep -q vcan && "
          "echo guest-has-vcan0; exit 3'");
  if (r.status == 77) GTEST_SKIP() << "user-mode Linux is not installed";
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("guest-has-vcan0"), std::string::npos) << r.output;
}

TEST(DriveEmulatorOnVcan, AnswersNmtSdoAndSyncUnderUserModeLinux) {
  const std::string log_path = std::string(TT_BINARY_DIR) + "/drive_emulator_uml_candump.log";
  std::filesystem::remove(log_path);
  // --realtime: the session spawns a cansend per request, 50 ms apart; on a
  // loaded host an unpinned guest can take over a second per spawn, past the
  // emulator's 1 s SDO timeout in the middle of the segmented upload.
  const std::string command = kSource + "/scripts/uml_run.sh --timeout 240 --realtime -- " +
                              kSource + "/tests/drive_emulator/uml_session.sh " +
                              DRIVE_EMULATOR_BIN + " " + TT_CONFIG_DIR + "/drive_emulator.yaml " +
                              log_path;
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << command;
  const int rc = WEXITSTATUS(raw);
  if (rc == 77) GTEST_SKIP() << "user-mode Linux is not installed";
  ASSERT_EQ(rc, 0) << command;

  const auto log = tt::can::readCandumpFile(log_path);
  ASSERT_FALSE(log.empty());
  for (const auto& l : log) EXPECT_EQ(l.interface, "vcan0");

  // Boot-up of both nodes, node 2 twice (power on, NMT reset node).
  EXPECT_EQ(framesWithId(log, 0x701).front(), Frame::make(0x701, {0x00}));
  const auto node2 = framesWithId(log, 0x702);
  ASSERT_EQ(node2.size(), 2u);
  for (const auto& f : node2) EXPECT_EQ(f, Frame::make(0x702, {0x00}));

  // The SDO answers in request order.
  const auto sdo = framesWithId(log, 0x581);
  ASSERT_EQ(sdo.size(), 10u);
  EXPECT_EQ(sdo[0], Frame::make(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  const std::string name = "tt-drive-sim shoulder_yaw";  // 0x1008 of node 1 (can.yaml joint 1)
  EXPECT_EQ(sdo[1], Frame::make(0x581, {0x41, 0x08, 0x10, 0x00,
                                        static_cast<std::uint8_t>(name.size()), 0, 0, 0}));
  std::string uploaded;
  for (int s = 2; s <= 5; ++s) {
    const Frame& f = sdo[static_cast<std::size_t>(s)];
    EXPECT_EQ((f.data[0] >> 4) & 1, (s - 2) & 1) << "toggle of segment " << s - 2;
    const int n = 7 - ((f.data[0] >> 1) & 7);
    uploaded.append(f.data.begin() + 1, f.data.begin() + 1 + n);
    EXPECT_EQ(f.data[0] & 1, s == 5 ? 1 : 0);
  }
  EXPECT_EQ(uploaded, name);
  EXPECT_EQ(sdo[6], Frame::make(0x581, {0x80, 0x34, 0x12, 0x00, 0x00, 0x00, 0x02, 0x06}));
  EXPECT_EQ(sdo[7], Frame::make(0x581, {0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(sdo[8], Frame::make(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(sdo[9], Frame::make(0x581, {0x4F, 0x61, 0x60, 0x00, 0x08, 0, 0, 0}));

  // Heartbeats of node 1 in operational after NMT start (0x1017 = 50 ms).
  int operational_beats = 0;
  for (const auto& f : framesWithId(log, 0x701)) operational_beats += f.data[0] == 0x05;
  EXPECT_GE(operational_beats, 2);

  // One TPDO1 per node per SYNC: statusword "switch on disabled" (0x0240)
  // and the ready posture in counts, computed here from the config files.
  ASSERT_EQ(framesWithId(log, 0x080).size(), 3u);
  const auto config =
      tt::drive_sim::loadEmulatorConfig(std::string(TT_CONFIG_DIR) + "/drive_emulator.yaml");
  for (std::uint8_t node = 1; node <= 2; ++node) {
    const auto tpdos = framesWithId(log, 0x180u + node);
    ASSERT_EQ(tpdos.size(), 3u) << "node " << int(node);
    const auto& d = config.drives[node - 1];
    const double counts = d.initial_joint_angle_rad * d.joint.gear_ratio *
                          static_cast<double>(d.joint.counts_per_rev) / (2 * std::numbers::pi);
    for (const auto& t : tpdos) {
      ASSERT_EQ(t.dlc, 6);
      EXPECT_EQ(tt::can::getU16(&t.data[0]), 0x0240);
      EXPECT_NEAR(static_cast<std::int32_t>(tt::can::getU32(&t.data[2])), counts, 1.0);
    }
  }
  // No EMCY: the injected fault is scheduled after the end of the run.
  EXPECT_TRUE(framesWithId(log, 0x081).empty());
  EXPECT_TRUE(framesWithId(log, 0x082).empty());
}

}  // namespace
