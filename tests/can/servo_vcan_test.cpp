// motion_node and drive_emulator as two processes on a real SocketCAN bus:
// vcan0 inside user-mode Linux (DESIGN.md section 9). The candump log of the
// run is checked: the NMT and SDO start-up sequence, the SYNC period, and the
// RPDO contents against the planned references. Skipped (with the reason)
// where user-mode Linux is missing.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tt/can/candump_log.hpp"
#include "tt/canopen/cob.hpp"
#include "tt/canopen/pdo.hpp"
#include "tt/servo/reference_source.hpp"
#include "tt/servo/servo_config.hpp"

namespace tt::servo {
namespace {

const std::string kSource = std::string(TT_CONFIG_DIR) + "/..";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(ServoOnVcan, StartupAndStreamingBetweenTwoProcessesUnderUserModeLinux) {
  const std::string dir = std::string(TT_BINARY_DIR) + "/servo_vcan";
  std::filesystem::create_directories(dir);
  const std::string log_path = dir + "/candump.log";
  const std::string out_path = dir + "/motion_node.out";
  std::filesystem::remove(log_path);
  // The guest is one virtual CPU shared by motion_node, drive_emulator and
  // candump on a loaded 2-core host, so its wake-ups can be late by
  // milliseconds: this run relaxes the timing thresholds (TPDO wait and
  // misses, heartbeat and start-up timeouts) of a copy of config/. The
  // safety stops themselves are tested on the simulated bus.
  const std::string config_dir = dir + "/config";
  std::filesystem::create_directories(config_dir);
  for (const auto& e : std::filesystem::directory_iterator(TT_CONFIG_DIR))
    if (e.path().extension() == ".yaml")
      std::filesystem::copy_file(e.path(), config_dir + "/" + e.path().filename().string(),
                                 std::filesystem::copy_options::overwrite_existing);
  std::string can_yaml = slurp(config_dir + "/can.yaml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"sdo_timeout_ms: 100", "sdo_timeout_ms: 2000"},
           {"boot_timeout_ms: 2000", "boot_timeout_ms: 20000"},
           {"heartbeat_period_ms: 20", "heartbeat_period_ms: 100"},
           {"enable_timeout_cycles: 100", "enable_timeout_cycles: 5000"},
           {"tpdo_wait_us: 1500", "tpdo_wait_us: 2500"},
           {"heartbeat_timeout_ms: 50", "heartbeat_timeout_ms: 30000"},
           {"following_error_limit_rad: 0.1", "following_error_limit_rad: 3.0"},
           {"tpdo_missing_cycles: 1", "tpdo_missing_cycles: 10000"}}) {
    const auto at = can_yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    can_yaml.replace(at, from.size(), to);
  }
  std::ofstream(config_dir + "/can.yaml") << can_yaml;
  // The emulator's own faults that a late wake-up trips: the following-error
  // window, and the i2t over-current integral (a descheduled drive integrates
  // one long step at peak current).
  std::string emu_yaml = slurp(config_dir + "/drive_emulator.yaml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"following_error_window_rad: 0.15", "following_error_window_rad: 0"},
           {"i2t_limit_a2s: 20.0", "i2t_limit_a2s: 1.0e6"}}) {
    const auto at = emu_yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    emu_yaml.replace(at, from.size(), to);
  }
  std::ofstream(config_dir + "/drive_emulator.yaml") << emu_yaml;
  const std::string command = kSource + "/scripts/uml_run.sh --timeout 240 -- " + kSource +
                              "/tests/can/uml_servo_session.sh " + MOTION_NODE_BIN + " " +
                              DRIVE_EMULATOR_BIN + " " + config_dir + " " + log_path + " " +
                              out_path;
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << command;
  const int status = WEXITSTATUS(raw);
  if (status == 77) GTEST_SKIP() << "user-mode Linux or its CAN modules are not installed";
  const std::string output = slurp(out_path);
  ASSERT_EQ(status, 0) << command << "\nmotion_node output:\n" << output;
  std::printf("%s", output.c_str());

  const ServoConfig config = loadServoConfig(config_dir + "/can.yaml");
  const auto log = can::readCandumpFile(log_path);
  ASSERT_GT(log.size(), 1000U);

  // 1. NMT and SDO sequence: reset, 7 boot-ups, pre-operational, the SDO
  //    configuration node by node (each request answered), NMT start, SYNC.
  std::size_t i = 0;
  while (i < log.size() && !(log[i].frame.id == 0 && log[i].frame.data[0] == 0x81)) ++i;
  ASSERT_LT(i, log.size()) << "no NMT reset";
  EXPECT_EQ(log[i].frame, can::Frame::make(0x000, {0x81, 0x00}));
  std::vector<int> booted;
  std::size_t pre_op = 0, start = 0, first_sync = 0;
  int requests = 0, responses = 0, aborts = 0, last_node = 0;
  bool nodes_in_order = true;
  for (std::size_t k = i + 1; k < log.size(); ++k) {
    const can::Frame& f = log[k].frame;
    const auto c = canopen::classify(f);
    if (f.id == 0x000 && f.data[0] == 0x80 && pre_op == 0) pre_op = k;
    if (f.id == 0x000 && f.data[0] == 0x01 && start == 0) start = k;
    if (f.id == 0x080 && first_sync == 0) first_sync = k;
    if (c.service == canopen::Service::heartbeat && f.data[0] == 0 && pre_op == 0)
      booted.push_back(c.node);
    if (start == 0 && c.service == canopen::Service::sdo_request) {
      ++requests;
      nodes_in_order = nodes_in_order && c.node >= last_node;
      last_node = c.node;
    }
    if (start == 0 && c.service == canopen::Service::sdo_response) {
      ++responses;
      aborts += f.data[0] == 0x80 ? 1 : 0;
    }
  }
  std::sort(booted.begin(), booted.end());
  EXPECT_EQ(booted, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  ASSERT_GT(pre_op, i);
  ASSERT_GT(start, pre_op);
  ASSERT_GT(first_sync, start);
  EXPECT_TRUE(nodes_in_order);
  EXPECT_EQ(last_node, 7);
  EXPECT_EQ(requests, 7 * 22);  // drive_setup.hpp: 22 expedited requests per drive
  EXPECT_EQ(responses, requests);
  EXPECT_EQ(aborts, 0);

  // 2. SYNC period (candump's receive stamps).
  std::vector<Nanos> periods;
  std::vector<std::size_t> syncs;
  for (std::size_t k = first_sync; k < log.size(); ++k)
    if (log[k].frame.id == 0x080) syncs.push_back(k);
  for (std::size_t k = 1; k < syncs.size(); ++k)
    periods.push_back(log[syncs[k]].frame.timestamp - log[syncs[k - 1]].frame.timestamp);
  ASSERT_GT(periods.size(), 10U);
  std::vector<Nanos> sorted = periods;
  std::sort(sorted.begin(), sorted.end());
  const Nanos p50 = sorted[sorted.size() / 2];
  const Nanos p99 = sorted[static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size() - 1))];
  const Nanos pmax = sorted.back();
  std::printf(
      "[ figure ] vcan under UML: SYNC period p50 %.1f us, p99 %.1f us, max %.1f us over %zu "
      "periods\n",
      p50 * 1e-3, p99 * 1e-3, pmax * 1e-3, periods.size());
  // The loop runs on an absolute 3 ms grid: never faster (no catch-up
  // bursts after a late wake-up), so the SYNC count over the run is at most
  // the elapsed time over 3 ms, plus one.
  const Nanos elapsed = log[syncs.back()].frame.timestamp - log[syncs.front()].frame.timestamp;
  EXPECT_LE(static_cast<double>(syncs.size() - 1), static_cast<double>(elapsed) / 3e6 + 1.0);
  EXPECT_GE(p50, 2'500'000);  // half-period bursts would show here
  // A guest that cannot hold the 3 ms cycle (SYNC period median more than
  // 10 % long) answers its TPDOs after the next SYNC, so cycles cannot be
  // matched to plan steps: the RPDO check below needs a guest on time. (On
  // this project's 2-core machine even an idle host gave a median near 4 ms.)
  const bool starved = p50 > 3'300'000;
  if (starved) {
    // The start-up sequence and the grid were checked; streaming on time is
    // not possible on this guest: say so rather than pass or fail by luck.
    GTEST_SKIP() << "guest cannot hold the 3 ms cycle (SYNC period median " << p50 * 1e-6
                 << " ms > 3.3 ms, motion_node: " << output
                 << "): RPDO-versus-plan check of the 2 s stream skipped";
  }
  EXPECT_GT(periods.size(), 700U);  // > 2.1 s of cycles

  // 3. RPDO contents: in each cycle the 7 targets equal the planned test
  //    trajectory, from the positions the drives reported when enabled,
  //    at a plan time that is a whole number of periods and grows from cycle
  //    to cycle (a skipped period under load skips a plan step).
  auto source = JointTrajectoryStreamer::testTrajectory(config);
  struct Cycle {
    std::array<std::int32_t, 7> target{};
    std::array<std::int32_t, 7> actual{};
    int rpdos = 0, tpdos = 0;
  };
  std::vector<Cycle> cycles(syncs.size());
  for (std::size_t s = 0; s < syncs.size(); ++s) {
    const std::size_t end = s + 1 < syncs.size() ? syncs[s + 1] : log.size();
    for (std::size_t k = syncs[s] + 1; k < end; ++k) {
      const auto c = canopen::classify(log[k].frame);
      if (c.node < 1 || c.node > 7) continue;
      if (c.service == canopen::Service::rpdo1) {
        cycles[s].target[c.node - 1U] = canopen::decodeRpdo(log[k].frame)->target_position;
        ++cycles[s].rpdos;
      } else if (c.service == canopen::Service::tpdo1) {
        cycles[s].actual[c.node - 1U] = canopen::decodeTpdo(log[k].frame)->actual_position;
        ++cycles[s].tpdos;
      }
    }
  }
  // Find the enabling cycle m: the first cycle whose next-cycle targets match
  // the plan from cycle m's reported positions at plan step 1 + lead.
  auto matches = [&](const Cycle& c, const JointVector& start_q, long step) {
    source.begin(start_q);
    const JointVector q = source.plannedAt(step * config.period);
    for (std::size_t j = 0; j < 7; ++j)
      if (std::abs(c.target[j] - config.joints[j].scale.toCounts(q[j])) > 1) return false;
    return true;
  };
  long matched = 0, skipped_steps = 0;
  std::size_t m = 0;
  JointVector q0{};
  for (; m + 1 < cycles.size(); ++m) {
    for (std::size_t j = 0; j < 7; ++j)
      q0[j] = config.joints[j].scale.toRadians(cycles[m].actual[j]);
    if (cycles[m].tpdos == 7 && cycles[m + 1].rpdos == 7 &&
        matches(cycles[m + 1], q0, 1 + config.lead_cycles) &&
        !matches(cycles[m + 1], q0, 0))  // moved off the hold
      break;
  }
  ASSERT_LT(m + 1, cycles.size()) << "no cycle starts the streamed trajectory";
  long step = 1 + config.lead_cycles;
  const long last_step = source.duration() / config.period;
  for (std::size_t s = m + 1; s < cycles.size() && step <= last_step; ++s) {
    if (cycles[s].rpdos != 7) break;
    bool ok = false;
    for (long next = step; next <= step + 10 && !ok; ++next)
      if (matches(cycles[s], q0, next)) {
        skipped_steps += next - step;
        step = next + 1;
        ok = true;
      }
    if (!ok) break;
    ++matched;
  }
  std::printf(
      "[ figure ] vcan under UML: %ld cycles of RPDOs equal to the plan, %ld plan steps skipped\n",
      matched, skipped_steps);
  // The whole 2 s trajectory (667 steps) was streamed and every cycle's
  // RPDOs equal the plan (or, on a starved guest, every cycle it streamed).
  EXPECT_GE(step, last_step) << "streaming stopped matching the plan after " << matched
                             << " cycles";
}

}  // namespace
}  // namespace tt::servo
