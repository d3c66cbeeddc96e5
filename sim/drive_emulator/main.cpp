// drive_emulator: emulated CiA 402 drives answering on a SocketCAN interface
// (vcan0 under user-mode Linux in the tests) in real time.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "tt/can/socketcan_bus.hpp"
#include "tt/core/log.hpp"
#include "tt/drive_sim/emulator.hpp"
#include "tt/drive_sim/emulator_config.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int /*signal*/) {
  g_stop.store(true);
}

int run(int argc, char** argv) {
  CLI::App app{"Emulated CiA 402 servo drives on a SocketCAN bus (see docs/drive_emulator.md)"};
  std::string config_path = "config/drive_emulator.yaml";
  std::string interface;
  std::vector<int> nodes;
  std::vector<std::string> injections;
  double duration_s = 0;
  double status_period_s = 5.0;
  std::string level = "info";
  app.add_option("-c,--config", config_path, "drive_emulator.yaml")->check(CLI::ExistingFile);
  app.add_option("-i,--interface", interface, "SocketCAN interface (overrides the config)");
  app.add_option("--nodes", nodes, "node ids to emulate (overrides the config), e.g. 1,2,3")
      ->delimiter(',')
      ->check(CLI::Range(1, 127));
  app.add_option("--inject", injections,
                 "fault injection, e.g. kind=silent,node=3,at_s=2,duration_s=1 (repeatable)");
  app.add_option("--duration", duration_s, "seconds to run (0 = until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--status-period", status_period_s, "seconds between status lines (0 = none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", level, "trace, debug, info, warn, error, off");
  CLI11_PARSE(app, argc, argv);

  tt::drive_sim::EmulatorConfig config;
  try {
    tt::log::setup("drive_emulator", level);
    config = tt::drive_sim::loadEmulatorConfig(config_path);
    for (const std::string& spec : injections) {
      config.faults.push_back(tt::drive_sim::parseFaultFlag(spec));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drive_emulator: %s\n", e.what());
    return 2;
  }
  if (!interface.empty()) config.interface = interface;
  if (!nodes.empty()) {
    std::vector<tt::drive_sim::DriveConfig> kept;
    for (const auto& d : config.drives) {
      for (int n : nodes)
        if (d.node_id == n) kept.push_back(d);
    }
    if (kept.size() != nodes.size()) {
      std::fprintf(stderr, "drive_emulator: --nodes names a node that is not in the config\n");
      return 2;
    }
    config.drives = kept;
  }

  tt::can::SocketCanBus bus;
  tt::can::SocketCanOptions options;
  options.interface = config.interface;
  if (const std::error_code ec = bus.open(options)) {
    std::fprintf(stderr,
                 "drive_emulator: cannot open CAN interface '%s': %s (this host kernel may have "
                 "no CAN: run it inside user-mode Linux, scripts/uml_run.sh)\n",
                 config.interface.c_str(), ec.message().c_str());
    return 1;
  }
  std::unique_ptr<tt::drive_sim::DriveEmulator> emulator;
  try {
    emulator = std::make_unique<tt::drive_sim::DriveEmulator>(config, bus);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drive_emulator: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  const tt::Nanos start = tt::monotonicNow();
  const tt::Nanos end = duration_s > 0 ? start + tt::fromSeconds(duration_s) : INT64_MAX;
  const tt::Nanos status_period = tt::fromSeconds(status_period_s);
  tt::Nanos next_status = status_period > 0 ? start + status_period : INT64_MAX;
  tt::Nanos next_step = start + config.poll_period;
  emulator->powerOn(start);
  spdlog::info("{} drives on {}, {} fault injections; ready", emulator->size(), config.interface,
               config.faults.size());
  std::fflush(nullptr);

  std::uint64_t receive_errors = 0;
  tt::log::RateLimit error_limit;
  tt::can::Frame frame;
  while (!g_stop.load()) {
    tt::Nanos now = tt::monotonicNow();
    if (now >= end) break;
    const std::error_code ec = bus.receive(frame, std::max<tt::Nanos>(0, next_step - now));
    now = tt::monotonicNow();
    if (!ec) {
      emulator->handle(frame, now);
    } else if (ec != tt::can::BusErrc::timeout && ec != tt::can::BusErrc::error_frame) {
      ++receive_errors;
      if (error_limit.allow(now)) {
        spdlog::warn("receive: {} ({} more suppressed)", ec.message(), error_limit.suppressed());
      }
    }
    if (now >= next_step) {
      emulator->step(now);
      next_step += config.poll_period;
      if (next_step <= now) next_step = now + config.poll_period;
    }
    if (now >= next_status) {
      next_status += status_period;
      for (std::size_t i = 0; i < emulator->size(); ++i) {
        const auto& d = emulator->at(i);
        spdlog::info("t={:.1f}s node {}: NMT {}, {}, position {} counts, {} SYNCs, {} TPDOs",
                     tt::toSeconds(now - start), d.nodeId(), toString(d.nmtState()),
                     toString(d.powerState()), d.joint().positionCounts(), d.counters().syncs,
                     d.counters().tpdos_sent);
      }
    }
  }
  for (std::size_t i = 0; i < emulator->size(); ++i) {
    const auto& d = emulator->at(i);
    spdlog::info("node {} end: NMT {}, {}, {} frames sent, {} send errors, {} SDO requests",
                 d.nodeId(), toString(d.nmtState()), toString(d.powerState()),
                 d.counters().frames_sent, d.counters().send_errors, d.counters().sdo_requests);
  }
  if (receive_errors > 0) spdlog::warn("{} receive errors", receive_errors);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Start-up errors are reported inside run(); this catches what is left
  // (e.g. std::bad_alloc) so the process never ends on an uncaught exception.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drive_emulator: %s\n", e.what());
    return 1;
  }
}
