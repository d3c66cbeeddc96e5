// drive_emulator: emulated CiA 402 drives answering on a SocketCAN interface
// (vcan0 under user-mode Linux in the tests) in real time.
#include <sched.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "tt/can/socketcan_bus.hpp"
#include "tt/can/tx_batch_bus.hpp"
#include "tt/core/cli_checks.hpp"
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
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::string config_path = "config/drive_emulator.yaml";
  std::string interface;
  std::vector<int> nodes;
  std::vector<std::string> injections;
  double duration_s = 0;
  double status_period_s = 5.0;
  std::string level = "info";
  int sched_fifo = 0;
  app.add_option("-c,--config", config_path, "drive_emulator.yaml")->check(CLI::ExistingFile);
  app.add_option("-i,--interface", interface, "SocketCAN interface (overrides the config)");
  app.add_option("--nodes", nodes, "node ids to emulate (overrides the config), e.g. 1,2,3")
      ->delimiter(',')
      ->check(CLI::Range(1, 127));
  app.add_option("--inject", injections,
                 "fault injection, e.g. kind=silent,node=3,at_s=2,duration_s=1 (repeatable)");
  app.add_option("--duration", duration_s, "seconds to run (0 = until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber)
      ->check(finite);
  app.add_option("--status-period", status_period_s, "seconds between status lines (0 = none)")
      ->check(CLI::NonNegativeNumber)
      ->check(finite);
  app.add_option("--log-level", level, "trace, debug, info, warn, error, off");
  app.add_option("--sched-fifo", sched_fifo,
                 "run at SCHED_FIFO with this priority (1-99; 0 = normal scheduling): the drives "
                 "must answer within the master's TPDO wait on a busy CPU")
      ->check(CLI::Range(0, 99));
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
      for (int n : nodes) {
        if (d.node_id == n) kept.push_back(d);
      }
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
  // The loop blocks in one recvmmsg at most this long (rounded up to the
  // kernel's tick): frames wake it, and the heartbeat step needs no more.
  options.receive_timeout = config.poll_period;
  if (const std::error_code ec = bus.open(options)) {
    std::fprintf(stderr,
                 "drive_emulator: cannot open CAN interface '%s': %s (this host kernel may have "
                 "no CAN: run it inside user-mode Linux, scripts/uml_run.sh)\n",
                 config.interface.c_str(), ec.message().c_str());
    return 1;
  }
  // The drives send through a batching layer: the seven TPDOs answering one
  // SYNC leave in one sendmmsg (docs/can.md: system calls are costly under
  // user-mode Linux).
  tt::can::TxBatchBus tx(bus);
  std::unique_ptr<tt::drive_sim::DriveEmulator> emulator;
  try {
    emulator = std::make_unique<tt::drive_sim::DriveEmulator>(config, tx);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drive_emulator: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (sched_fifo > 0) {
    sched_param p{};
    p.sched_priority = sched_fifo;
    if (::sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      std::fprintf(stderr, "drive_emulator: SCHED_FIFO %d: %s (needs CAP_SYS_NICE)\n", sched_fifo,
                   std::strerror(errno));
      return 1;
    }
  }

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
  std::uint64_t send_errors = 0;
  tt::log::RateLimit error_limit;
  std::array<tt::can::Frame, 64> frames;
  if (tx.flush()) ++send_errors;  // the boot-ups
  // One system call per wake-up where it can (docs/can.md): a blocking
  // recvmmsg; each frame is handled at its kernel receive stamp (the time it
  // was on the bus, as a drive samples at SYNC), so a burst needs no clock
  // read; only a wait that timed out reads the clock.
  tt::Nanos now = start;
  while (!g_stop.load()) {
    std::size_t count = 0;
    const std::error_code ec = bus.receiveBlocking(frames, count);
    if (ec == tt::can::BusErrc::timeout) now = std::max(now, tt::monotonicNow());
    for (std::size_t k = 0; k < count; ++k) {
      if (frames[k].error) continue;  // controller state: nothing to answer
      now = std::max(now, frames[k].timestamp);
      emulator->handle(frames[k], now);
    }
    if (now >= end) break;
    if (ec && ec != tt::can::BusErrc::timeout && ec != tt::can::BusErrc::error_frame &&
        ec != tt::can::BusErrc::bus_off) {
      now = std::max(now, tt::monotonicNow());  // a failing socket must not stop the clock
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
    if (tx.flush()) ++send_errors;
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
  if (send_errors > 0) {
    spdlog::warn("{} failed batch sends, {} frames dropped", send_errors, tx.dropped());
  }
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
