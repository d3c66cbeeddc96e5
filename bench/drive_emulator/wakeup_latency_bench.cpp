// wakeup_latency_bench: the 3 ms servo loop's wake-up latency (how late
// clock_nanosleep(TIMER_ABSTIME) returns) while the loop writes 15 frames a
// cycle (SYNC, 7 RPDOs, 7 TPDO-sized frames), as DESIGN.md section 9 quotes
// for vcan under user-mode Linux. --bus sim measures the same loop on the
// in-process SimBus (the host reference); --bus socketcan on vcan0 (inside
// UML: scripts/uml_run.sh). Prints one table row: wake-up p50, p99, max,
// the time of the 15 sends, and overruns (a cycle ending past the next
// deadline resynchronises the loop).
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

int main(int argc, char** argv) {
  CLI::App app{"3 ms loop wake-up latency while writing 15 CAN frames per cycle"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::string bus_kind = "sim";
  std::string interface = "vcan0";
  int cycles = 2000;
  double period_ms = 3.0;
  app.add_option("--bus", bus_kind, "sim or socketcan")->check(CLI::IsMember({"sim", "socketcan"}));
  app.add_option("--interface", interface, "SocketCAN interface");
  app.add_option("--cycles", cycles, "cycles to measure")->check(CLI::Range(10, 10000000));
  app.add_option("--period-ms", period_ms, "loop period")
      ->check(CLI::Range(0.1, 1000.0))
      ->check(finite);
  CLI11_PARSE(app, argc, argv);

  tt::can::SimBus sim;
  std::unique_ptr<tt::can::SimBusEndpoint> sim_tx;
  std::unique_ptr<tt::can::SimBusEndpoint> sim_rx;
  tt::can::SocketCanBus socket_bus;
  tt::can::Bus* bus = nullptr;
  if (bus_kind == "sim") {
    sim_tx = sim.connect("loop");
    sim_rx = sim.connect("sink");
    bus = sim_tx.get();
  } else {
    tt::can::SocketCanOptions options;
    options.interface = interface;
    if (const std::error_code ec = socket_bus.open(options)) {
      std::fprintf(stderr, "wakeup_latency_bench: cannot open %s: %s\n", interface.c_str(),
                   ec.message().c_str());
      return 1;
    }
    bus = &socket_bus;
  }

  std::vector<tt::Nanos> late(static_cast<std::size_t>(cycles));
  std::vector<tt::Nanos> send_time(static_cast<std::size_t>(cycles));
  int overruns = 0;
  const tt::Nanos period = tt::fromMillis(period_ms);
  std::uint64_t send_errors = 0;
  tt::can::Frame drain;
  tt::Nanos deadline = tt::monotonicNow() + period;
  for (int c = 0; c < cycles; ++c) {
    tt::sleepUntil(deadline);
    const tt::Nanos woke = tt::monotonicNow();
    late[static_cast<std::size_t>(c)] = woke - deadline;
    send_errors += static_cast<bool>(bus->send(tt::can::Frame::make(0x080, {})));
    for (std::uint32_t node = 1; node <= 7; ++node) {
      send_errors +=
          static_cast<bool>(bus->send(tt::can::Frame::make(0x200 + node, {0x0F, 0, 1, 2, 3, 4})));
    }
    for (std::uint32_t node = 1; node <= 7; ++node) {
      send_errors += static_cast<bool>(
          bus->send(tt::can::Frame::make(0x180 + node, {0x37, 0x02, 1, 2, 3, 4})));
    }
    if (sim_rx) {
      while (!sim_rx->receive(drain, 0)) {
      }
    }
    const tt::Nanos done = tt::monotonicNow();
    send_time[static_cast<std::size_t>(c)] = done - woke;
    deadline += period;
    // A cycle that ends past the next deadline is an overrun: resynchronise
    // (as a servo loop must) instead of letting the lateness pile up.
    if (done > deadline) {
      ++overruns;
      deadline = done + period;
    }
  }
  std::sort(late.begin(), late.end());
  std::sort(send_time.begin(), send_time.end());
  auto at = [](const std::vector<tt::Nanos>& v, double p) {
    return tt::toSeconds(v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))]) * 1e6;
  };
  auto pct = [&](double p) { return at(late, p); };
  std::printf(
      "| bus | cycles | period ms | wake-up p50 us | p99 us | max us | 15 sends p50 us | p99 us | "
      "overruns | send errors |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::printf("| %s | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %d | %llu |\n",
              bus_kind.c_str(), cycles, period_ms, pct(0.5), pct(0.99), pct(1.0),
              at(send_time, 0.5), at(send_time, 0.99), overruns,
              static_cast<unsigned long long>(send_errors));
  return 0;
}
