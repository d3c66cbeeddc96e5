// can_record: records a SocketCAN interface in candump's log format (as
// `candump -L` does), reading in bursts. candump wakes up and makes three or
// four system calls for every frame; under user-mode Linux, where each call
// costs tens of microseconds, that alone ate the guest's 3 ms servo cycle
// (docs/can.md). can_record sleeps `--read-period-ms`, then takes everything
// queued with one recvmmsg per 64 frames; the kernel's receive stamps
// (SO_TIMESTAMP, the ones candump prints) keep the timing exact, and the
// kernel's drop counter (SO_RXQ_OVFL) proves no frame was lost.
#include <sched.h>

#include <CLI/CLI.hpp>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

#include "tt/can/candump_log.hpp"
#include "tt/can/socketcan_bus.hpp"
#include "tt/core/cli_checks.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int /*signal*/) {
  g_stop.store(true);
}

int run(int argc, char** argv) {
  CLI::App app{"Record a SocketCAN interface in candump -L format, reading in bursts"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::string interface = "vcan0";
  std::string output;
  double read_period_ms = 20.0;
  int buffer_bytes = 4 << 20;
  double duration_s = 0;
  int sched_fifo = 0;
  app.add_option("-i,--interface", interface, "SocketCAN interface");
  app.add_option("-o,--output", output, "log file (candump -L format)")->required();
  app.add_option("--read-period-ms", read_period_ms, "sleep between two reads of the socket")
      ->check(CLI::Range(0.1, 1000.0))
      ->check(finite);
  app.add_option("--buffer-bytes", buffer_bytes,
                 "socket receive buffer: room for every frame of one read period")
      ->check(CLI::Range(1 << 16, 1 << 28));
  app.add_option("--duration", duration_s, "seconds to record (0 = until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber)
      ->check(finite);
  app.add_option("--sched-fifo", sched_fifo,
                 "run at SCHED_FIFO with this priority (1-99; 0 = normal): a recorder starved "
                 "longer than its buffer lasts loses frames")
      ->check(CLI::Range(0, 99));
  CLI11_PARSE(app, argc, argv);
  if (sched_fifo > 0) {
    sched_param p{};
    p.sched_priority = sched_fifo;
    if (::sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      std::fprintf(stderr, "can_record: SCHED_FIFO %d: %s (needs CAP_SYS_NICE)\n", sched_fifo,
                   std::strerror(errno));
      return 1;
    }
  }

  tt::can::SocketCanBus bus;
  tt::can::SocketCanOptions options;
  options.interface = interface;
  options.realtime_timestamps = true;  // candump's time base
  options.receive_buffer_bytes = buffer_bytes;
  if (const std::error_code ec = bus.open(options)) {
    std::fprintf(stderr, "can_record: cannot open CAN interface '%s': %s\n", interface.c_str(),
                 ec.message().c_str());
    return 1;
  }
  const int buffer_granted = bus.receiveBufferBytes();
  tt::can::CandumpWriter writer;
  if (const std::error_code ec = writer.open(output, interface)) {
    std::fprintf(stderr, "can_record: cannot write '%s': %s\n", output.c_str(),
                 ec.message().c_str());
    return 1;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const tt::Nanos period = tt::fromSeconds(read_period_ms * 1e-3);
  const tt::Nanos end =
      duration_s > 0 ? tt::monotonicNow() + tt::fromSeconds(duration_s) : INT64_MAX;
  std::array<tt::can::Frame, 64> frames;
  std::uint64_t receive_errors = 0;
  auto drain = [&] {
    for (;;) {
      std::size_t count = 0;
      const std::error_code ec = bus.receiveBatch(frames, 0, count);
      for (std::size_t k = 0; k < count; ++k) writer.write(frames[k]);
      if (ec && ec != tt::can::BusErrc::timeout && ec != tt::can::BusErrc::error_frame &&
          ec != tt::can::BusErrc::bus_off) {
        ++receive_errors;
      }
      if (count < frames.size()) return;
    }
  };
  while (!g_stop.load()) {
    // A relative sleep: the reads need no grid, only a bound on the backlog.
    const timespec ts{static_cast<time_t>(period / tt::kNanosPerSecond),
                      static_cast<long>(period % tt::kNanosPerSecond)};
    clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);  // EINTR: a signal, checked above
    drain();
    if (end != INT64_MAX && tt::monotonicNow() >= end) break;
  }
  drain();
  writer.close();
  const tt::can::BusStats s = bus.stats();
  std::fprintf(stderr,
               "can_record: %llu frames, %llu dropped, %llu receive errors (receive buffer %d "
               "bytes, read every %.1f ms)\n",
               static_cast<unsigned long long>(writer.linesWritten()),
               static_cast<unsigned long long>(s.rx_dropped),
               static_cast<unsigned long long>(receive_errors), buffer_granted, read_period_ms);
  return s.rx_dropped > 0 || receive_errors > 0 ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_record: %s\n", e.what());
    return 1;
  }
}
