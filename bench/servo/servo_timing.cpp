// Real-time figures of the servo loop on the simulated bus: the 3 ms loop
// (clock_nanosleep on an absolute grid) in its own thread, the 7 emulated
// drives in another thread polling their SimBus endpoint, as two nodes on a
// bus are. Prints, from the SYNC frames' bus timestamps, the SYNC period and
// its jitter (p50, p99, max), the loop's wake-up latency and cycle CPU time,
// the start-up time to operation enabled, and the computed bus load.
//
//   servo_timing [--cycles 3000] [--sched-fifo] [--config config/can.yaml]
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "tt/can/sim_bus.hpp"
#include "tt/drive_sim/emulator.hpp"
#include "tt/servo/servo_loop.hpp"

using namespace tt;

namespace {

void printRow(const char* what, const servo::SampleRing::Summary& s, Nanos offset = 0) {
  fmt::print("{:<34} {:>10.1f} {:>10.1f} {:>10.1f} {:>8}\n", what, (s.p50 - offset) * 1e-3,
             (s.p99 - offset) * 1e-3, (s.max - offset) * 1e-3, s.count);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("servo loop timing on the simulated bus");
  std::string config_path = std::string(TT_CONFIG_DIR) + "/can.yaml";
  int cycles = 3000;
  bool fifo = false;
  app.add_option("--config", config_path, "can.yaml")->check(CLI::ExistingFile);
  app.add_option("--cycles", cycles, "servo cycles to run")->check(CLI::Range(10, 10000000));
  app.add_flag("--sched-fifo", fifo, "run the servo thread SCHED_FIFO (needs CAP_SYS_NICE)");
  CLI11_PARSE(app, argc, argv);
  try {
    auto config = servo::loadServoConfig(config_path);
    config.test_duration_s = std::max(config.test_duration_s, cycles * toSeconds(config.period));
    can::SimBus bus(can::SimBus::Options{8192, nullptr});
    std::vector<Nanos> syncs;
    syncs.reserve(static_cast<std::size_t>(cycles) + 16);
    bus.setTap([&](const can::Frame& f) {
      if (f.id == 0x080 && syncs.size() < syncs.capacity()) syncs.push_back(f.timestamp);
    });
    auto master = bus.connect("master");
    auto drives_ep = bus.connect("drives");
    drive_sim::EmulatorConfig ec;
    for (std::size_t i = 0; i < config.joint_count; ++i) {
      drive_sim::DriveConfig d;
      d.node_id = config.joints[i].node_id;
      d.joint.gear_ratio = config.joints[i].scale.gear_ratio;
      d.joint.counts_per_rev =
          static_cast<std::int64_t>(config.joints[i].scale.counts_per_motor_rev);
      d.initial_joint_angle_rad = 0.5 * (config.joints[i].min_rad + config.joints[i].max_rad);
      ec.drives.push_back(d);
    }
    drive_sim::DriveEmulator emu(ec, *drives_ep);
    std::atomic<bool> stop{false};
    emu.powerOn(monotonicNow());
    std::thread drives([&] {
      // The drives are another node: with --sched-fifo they get real-time
      // priority too (one below the master), as on their own controllers.
      if (fifo) (void)servo::applyRealtime(true, config.priority - 1, false);
      can::Frame f;
      while (!stop.load(std::memory_order_relaxed)) {
        // Block until a frame comes (or 200 us pass), then hand it and all
        // queued ones to the drives: a node reacting as soon as frames arrive.
        const auto ec2 = drives_ep->receive(f, 200 * kNanosPerMicro);
        const Nanos now = monotonicNow();
        if (!ec2) emu.handle(f, now);
        emu.poll(now);
      }
    });
    auto source = servo::JointTrajectoryStreamer::testTrajectory(config);
    servo::ServoLoop loop(config, *master, source);
    const servo::StartupResult r = loop.configure();
    if (!r.ok) {
      stop = true;
      drives.join();
      fmt::print(stderr, "servo_timing: start-up refused: {}\n", r.error);
      return 1;
    }
    std::atomic<bool> loop_stop{false};
    std::thread servo_thread([&] {
      if (fifo) {
        const std::string err = servo::applyRealtime(true, config.priority, false);
        if (!err.empty()) fmt::print(stderr, "servo_timing: {}\n", err);
      }
      loop.run(loop_stop, static_cast<std::uint64_t>(cycles));
    });
    fmt::print(stderr, "servo_timing: running {} cycles ({:.1f} s)...\n", cycles,
               cycles * toSeconds(config.period));
    servo_thread.join();
    stop = true;
    drives.join();

    std::vector<Nanos> periods;
    for (std::size_t i = 1; i < syncs.size(); ++i) periods.push_back(syncs[i] - syncs[i - 1]);
    servo::SampleRing ring(periods.size());
    servo::SampleRing jitter(periods.size());
    for (Nanos p : periods) {
      ring.add(p);
      jitter.add(std::abs(p - config.period));
    }
    fmt::print(
        "servo timing on the simulated bus: {} cycles of {:.1f} ms, 7 emulated drives in "
        "their own thread{}\n",
        cycles, toSeconds(config.period) * 1e3, fifo ? ", SCHED_FIFO" : "");
    fmt::print("{:<34} {:>10} {:>10} {:>10} {:>8}\n", "quantity (us)", "p50", "p99", "max", "n");
    printRow("SYNC period", ring.summary());
    printRow("|SYNC period - 3 ms| (jitter)", jitter.summary());
    printRow("wake-up latency (clock_nanosleep)", loop.stats().wake_latency.summary());
    printRow("cycle CPU time without waits", loop.stats().compute.summary());
    fmt::print(
        "start-up (configure) {:.1f} ms; start-up to operation enabled {:.1f} ms ({} cycles)\n",
        toSeconds(r.duration) * 1e3, toSeconds(loop.enabledAt() - loop.startupBegan()) * 1e3,
        loop.enabledCycle());
    fmt::print(
        "bus load: {} bits per cycle (worst-case stuffing) + {:.1f} heartbeat bits = {:.1f}% "
        "of {:.0f} kbit/s\n",
        r.bus_load.bits_per_cycle, r.bus_load.heartbeat_bits_per_cycle, 100 * r.bus_load.load,
        config.bitrate / 1e3);
    const auto& c = loop.stats().counters;
    fmt::print("missed TPDOs {}, late TPDOs {}, overruns {}, state {}{}\n", c.missed_tpdos,
               c.late_tpdos, c.overruns, servo::toString(loop.state()),
               loop.stopReport().reason == servo::StopReason::none
                   ? ""
                   : " (" + loop.describeStop() + ")");
  } catch (const std::exception& e) {
    fmt::print(stderr, "servo_timing: {}\n", e.what());
    return 2;
  }
  return 0;
}
