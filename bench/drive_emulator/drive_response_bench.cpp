// drive_response_bench: how fast the emulated drives answer a SYNC. Acts as
// a minimal master: NMT start, then every 3 ms a SYNC and 7 RPDOs, and waits
// for the 7 TPDOs; reports the SYNC-to-last-TPDO time (p50, p99, max) and the
// cycles in which a TPDO missed the wait. --bus socketcan talks to a
// drive_emulator process (inside UML: scripts/uml_run.sh); --bus sim runs the
// emulator in-process on a SimBus (the reference: no kernel, no second
// process).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tt/can/sim_bus.hpp"
#include "tt/can/socketcan_bus.hpp"
#include "tt/core/cli_checks.hpp"
#include "tt/core/time.hpp"
#include "tt/drive_sim/emulator.hpp"

int main(int argc, char** argv) {
  CLI::App app{"SYNC-to-TPDO response time of 7 emulated drives"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::string bus_kind = "sim";
  std::string interface = "vcan0";
  int cycles = 1000;
  double wait_us = 2500;
  double period_ms = 3.0;
  app.add_option("--bus", bus_kind, "sim or socketcan")->check(CLI::IsMember({"sim", "socketcan"}));
  app.add_option("--interface", interface, "SocketCAN interface");
  app.add_option("--cycles", cycles, "cycles to measure")->check(CLI::Range(10, 10000000));
  app.add_option("--wait-us", wait_us, "longest wait for the TPDOs (below the period)")
      ->check(CLI::Range(10.0, 1e6))
      ->check(finite);
  app.add_option("--period-ms", period_ms, "cycle period")
      ->check(CLI::Range(0.5, 1000.0))
      ->check(finite);
  CLI11_PARSE(app, argc, argv);

  tt::can::SimBus sim;
  std::unique_ptr<tt::can::SimBusEndpoint> master_ep;
  std::unique_ptr<tt::can::SimBusEndpoint> drives_ep;
  std::unique_ptr<tt::drive_sim::DriveEmulator> emulator;
  tt::can::SocketCanBus socket_bus;
  tt::can::Bus* bus = nullptr;
  if (bus_kind == "sim") {
    master_ep = sim.connect("master");
    drives_ep = sim.connect("drives");
    tt::drive_sim::EmulatorConfig config;
    for (int n = 1; n <= 7; ++n) {
      tt::drive_sim::DriveConfig d;
      d.node_id = static_cast<std::uint8_t>(n);
      config.drives.push_back(d);
    }
    emulator = std::make_unique<tt::drive_sim::DriveEmulator>(config, *drives_ep);
    drives_ep->setHandler(
        [&](const tt::can::Frame& f) { emulator->handle(f, tt::monotonicNow()); });
    emulator->powerOn(tt::monotonicNow());
    bus = master_ep.get();
  } else {
    tt::can::SocketCanOptions options;
    options.interface = interface;
    if (const std::error_code ec = socket_bus.open(options)) {
      std::fprintf(stderr, "drive_response_bench: cannot open %s: %s\n", interface.c_str(),
                   ec.message().c_str());
      return 1;
    }
    bus = &socket_bus;
  }

  tt::can::Frame f;
  bus->send(tt::can::Frame::make(0x000, {0x01, 0x00}));  // NMT start all
  const tt::Nanos settle = tt::monotonicNow() + 100 * tt::kNanosPerMilli;
  while (tt::monotonicNow() < settle) bus->receive(f, tt::kNanosPerMilli);

  const tt::Nanos period = tt::fromMillis(period_ms);
  if (tt::fromMicros(wait_us) >= period) {
    std::fprintf(stderr, "drive_response_bench: --wait-us must be below the period\n");
    return 2;
  }
  const tt::Nanos wait = tt::fromMicros(wait_us);
  std::vector<tt::Nanos> response;
  int missed = 0;
  tt::Nanos deadline = tt::monotonicNow() + period;
  for (int c = 0; c < cycles; ++c) {
    tt::sleepUntil(deadline);
    const tt::Nanos sync_time = tt::monotonicNow();
    bus->send(tt::can::Frame::make(0x080, {}));
    for (std::uint32_t n = 1; n <= 7; ++n)
      bus->send(tt::can::Frame::make(0x200 + n, {0, 0, 0, 0, 0, 0}));
    unsigned seen = 0;
    tt::Nanos last = 0;
    while (seen != 0xFE) {
      const tt::Nanos left = sync_time + wait - tt::monotonicNow();
      if (left <= 0 || bus->receive(f, left)) break;
      if (f.id > 0x180 && f.id <= 0x187) {
        seen |= 1u << (f.id - 0x180);
        last = tt::monotonicNow();
      }
    }
    if (seen == 0xFE) {
      response.push_back(last - sync_time);
    } else {
      ++missed;
    }
    deadline += period;
    if (tt::monotonicNow() > deadline) deadline = tt::monotonicNow() + period;
  }
  std::sort(response.begin(), response.end());
  auto pct = [&](double p) {
    return response.empty() ? -1.0
                            : tt::toSeconds(response[static_cast<std::size_t>(
                                  p * static_cast<double>(response.size() - 1))]) *
                                  1e6;
  };
  std::printf(
      "| bus | period ms | cycles | SYNC to 7th TPDO p50 us | p99 us | max us | cycles "
      "missing a TPDO (wait %.0f us) |\n",
      wait_us);
  std::printf("|---|---|---|---|---|---|---|\n");
  std::printf("| %s | %.1f | %d | %.1f | %.1f | %.1f | %d |\n", bus_kind.c_str(), period_ms, cycles,
              pct(0.5), pct(0.99), pct(1.0), missed);
  return 0;
}
