// motion_node and drive_emulator as two processes on a real SocketCAN bus:
// vcan0 inside user-mode Linux (DESIGN.md section 9). The candump-format log
// of the run (can_record; candump itself records the start-up and must agree
// with it frame for frame) is checked: the NMT and SDO start-up sequence,
// the SYNC period, and the RPDO contents against the planned references. A
// guest that cannot hold the 3 ms cycle fails, quoting its measured
// system-call and wake-up cost. Skipped (with the reason) where user-mode
// Linux is missing.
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
#include "tt/servo/reference_limiter.hpp"
#include "tt/servo/reference_source.hpp"
#include "tt/servo/servo_config.hpp"

namespace tt::servo {
namespace {

const std::string kSource = std::string(TT_CONFIG_DIR) + "/..";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Sets every `key: value` of a YAML text (block or flow style) to `value`;
// returns how many it changed.
int setEvery(std::string& yaml, const std::string& key, const std::string& value) {
  int changed = 0;
  const std::string pattern = key + ": ";
  for (auto at = yaml.find(pattern); at != std::string::npos; at = yaml.find(pattern, at)) {
    const auto begin = at + pattern.size();
    const auto end = yaml.find_first_of(",} \n", begin);
    yaml.replace(begin, (end == std::string::npos ? yaml.size() : end) - begin, value);
    at = begin + value.size();
    ++changed;
  }
  return changed;
}

TEST(ServoOnVcan, StartupAndStreamingBetweenTwoProcessesUnderUserModeLinux) {
  const std::string dir = std::string(TT_BINARY_DIR) + "/servo_vcan";
  std::filesystem::create_directories(dir);
  const std::string log_path = dir + "/candump.log";
  const std::string out_path = dir + "/motion_node.out";
  std::filesystem::remove(log_path);
  std::filesystem::remove(log_path + ".candump");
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
           {"tpdo_missing_cycles: 1", "tpdo_missing_cycles: 10000"},
           {"cycle_time_every_cycles: 1", "cycle_time_every_cycles: 16"},
           // The servo thread first on the guest's one CPU (docs/can.md).
           {"sched_fifo: false", "sched_fifo: true"}}) {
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
           // Frames are handled when they come; the periodic step only
           // serves heartbeats (100 ms here): fewer wake-ups in the guest.
           {"poll_period_ms: 1.0", "poll_period_ms: 10.0"}}) {
    const auto at = emu_yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    emu_yaml.replace(at, from.size(), to);
  }
  // Every i2t limit, the drive's and the per-joint overrides.
  ASSERT_GE(setEvery(emu_yaml, "i2t_limit_a2s", "1.0e6"), 1);
  std::ofstream(config_dir + "/drive_emulator.yaml") << emu_yaml;
  // candump records the first frames (the start-up): NMT, boot-ups, SDO.
  constexpr std::size_t kCandumpFrames = 200;
  const std::string command = kSource + "/scripts/uml_run.sh --timeout 240 --realtime -- " +
                              kSource + "/tests/can/uml_servo_session.sh " + MOTION_NODE_BIN + " " +
                              DRIVE_EMULATOR_BIN + " " + CAN_RECORD_BIN + " " + GUEST_PROBE_BIN +
                              " " + config_dir + " " + log_path + " " + out_path + " " +
                              std::to_string(kCandumpFrames);
  const int raw = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << command;
  const int status = WEXITSTATUS(raw);
  if (status == 77) GTEST_SKIP() << "user-mode Linux or its CAN modules are not installed";
  const std::string output = slurp(out_path);
  const std::string probe = slurp(out_path + ".probe");
  const std::string recorder = slurp(out_path + ".record");
  ASSERT_EQ(status, 0) << command << "\nmotion_node output:\n"
                       << output << "\ncan_record: " << recorder << "\n"
                       << probe;
  std::printf("%s%s%s", probe.c_str(), recorder.c_str(), output.c_str());
  EXPECT_NE(recorder.find(" 0 dropped, 0 receive errors"), std::string::npos) << recorder;

  const ServoConfig config = loadServoConfig(config_dir + "/can.yaml");
  const auto log = can::readCandumpFile(log_path);
  ASSERT_GT(log.size(), 1000U);

  // 0. candump's own log of the start-up equals can_record's, frame for frame
  //    and stamp for stamp (both print the kernel's SO_TIMESTAMP).
  const auto dumped = can::readCandumpFile(log_path + ".candump");
  ASSERT_EQ(dumped.size(), kCandumpFrames);
  std::size_t first = 0;
  while (first < log.size() && log[first].frame.timestamp != dumped[0].frame.timestamp) ++first;
  ASSERT_LT(first + kCandumpFrames, log.size())
      << "candump's first frame is not in can_record's log";
  for (std::size_t k = 0; k < kCandumpFrames; ++k) {
    EXPECT_EQ(log[first + k].frame, dumped[k].frame) << "frame " << k;
    EXPECT_EQ(log[first + k].frame.timestamp, dumped[k].frame.timestamp) << "frame " << k;
    EXPECT_EQ(log[first + k].interface, dumped[k].interface);
  }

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
  // The 3 ms cycle held: a SYNC period median at most 10 % long. A guest
  // that misses it fails here with its measured cause (what one system call
  // and one wake-up cost in it, docs/can.md), not by luck further down.
  ASSERT_LE(p50, 3'300'000) << "guest cannot hold the 3 ms cycle: SYNC period median " << p50 * 1e-6
                            << " ms > 3.3 ms; guest " << probe << "motion_node: " << output;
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
  // Each streamed cycle's targets are the plan at that cycle's step passed
  // through the reference limiter (ServoLoop's own limits): when a late
  // wake-up skips a period the plan jumps a step, and the limiter spreads
  // the jump at the acceleration limits over the next cycles.
  auto equalsCounts = [&](const Cycle& c, const JointVector& q) {
    for (std::size_t j = 0; j < 7; ++j)
      if (std::abs(c.target[j] - config.joints[j].scale.toCounts(q[j])) > 1) return false;
    return true;
  };
  auto limitedPlan = [&](ReferenceLimiter& limiter, long step) -> const JointVector& {
    return limiter.step(source.plannedAt(step * config.period));
  };
  // Find the enabling cycle m: the first whose next cycle's targets are the
  // plan's first streamed step (1 + lead) from cycle m's reported positions.
  long matched = 0, skipped_steps = 0, limited = 0;
  std::size_t m = 0;
  JointVector q0{};
  ReferenceLimiter limiter(config);
  for (; m + 1 < cycles.size(); ++m) {
    for (std::size_t j = 0; j < 7; ++j)
      q0[j] = config.joints[j].scale.toRadians(cycles[m].actual[j]);
    if (cycles[m].tpdos != 7 || cycles[m + 1].rpdos != 7) continue;
    source.begin(q0);
    limiter.reset(q0);
    ReferenceLimiter first = limiter;
    if (equalsCounts(cycles[m + 1], limitedPlan(first, 1 + config.lead_cycles)) &&
        !equalsCounts(cycles[m + 1], q0)) {  // moved off the hold
      break;
    }
  }
  ASSERT_LT(m + 1, cycles.size()) << "no cycle starts the streamed trajectory";
  long step = 1 + config.lead_cycles;
  const long last_step = source.duration() / config.period;
  std::string mismatch;
  for (std::size_t s = m + 1; s < cycles.size() && step <= last_step; ++s) {
    if (cycles[s].rpdos != 7) {
      mismatch = "cycle without 7 RPDOs";
      break;
    }
    bool ok = false;
    for (long next = step; next <= step + 10 && !ok; ++next) {
      ReferenceLimiter trial = limiter;
      if (equalsCounts(cycles[s], limitedPlan(trial, next))) {
        const JointVector raw = source.plannedAt(next * config.period);
        limited += equalsCounts(cycles[s], raw) ? 0 : 1;
        skipped_steps += next - step;
        step = next + 1;
        limiter = trial;
        ok = true;
      }
    }
    if (!ok) {
      const JointVector want = source.plannedAt(step * config.period);
      mismatch = "cycle " + std::to_string(s) + ": joint 1 target " +
                 std::to_string(cycles[s].target[0]) + " counts, plan step " +
                 std::to_string(step) + " " +
                 std::to_string(config.joints[0].scale.toCounts(want[0])) + " counts";
      break;
    }
    ++matched;
  }
  std::printf(
      "[ figure ] vcan under UML: %ld cycles of RPDOs equal to the plan, %ld plan steps skipped, "
      "%ld cycles shaped by the limiter\n",
      matched, skipped_steps, limited);
  // The whole 2 s trajectory (667 steps) was streamed and every cycle's
  // RPDOs equal the (limited) plan.
  EXPECT_GE(step, last_step) << "streaming stopped matching the plan after " << matched
                             << " cycles: " << mismatch;
}

}  // namespace
}  // namespace tt::servo
