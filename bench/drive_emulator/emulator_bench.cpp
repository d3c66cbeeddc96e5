// CPU time of one 3 ms cycle of the 7-drive emulator (SYNC, 7 RPDOs, the
// dynamics over 3 ms, 7 TPDOs) on the SimBus: what the emulator costs its
// host. Reference in the same run: one drive's cycle.
#include <benchmark/benchmark.h>

#include <memory>

#include "tt/can/sim_bus.hpp"
#include "tt/drive_sim/emulator.hpp"

namespace {

void cycle(benchmark::State& state, int drives) {
  tt::ManualClock clock(0);
  tt::can::SimBus bus(tt::can::SimBus::Options{4096, &clock});
  auto master = bus.connect("master");
  auto ep = bus.connect("drives");
  tt::drive_sim::EmulatorConfig config;
  for (int n = 1; n <= drives; ++n) {
    tt::drive_sim::DriveConfig d;
    d.node_id = static_cast<std::uint8_t>(n);
    config.drives.push_back(d);
  }
  tt::drive_sim::DriveEmulator emu(config, *ep);
  ep->setHandler([&](const tt::can::Frame& f) { emu.handle(f, f.timestamp); });
  emu.powerOn(0);
  master->send(tt::can::Frame::make(0x000, {0x01, 0x00}));
  tt::can::Frame rx;
  std::int32_t target = 0;
  for (auto _ : state) {
    master->send(tt::can::Frame::make(0x080, {}));
    ++target;
    for (int n = 1; n <= drives; ++n) {
      tt::can::Frame r;
      r.id = 0x200u + static_cast<std::uint32_t>(n);
      r.dlc = 6;
      tt::can::putU16(&r.data[0], 0x0F);
      tt::can::putU32(&r.data[2], static_cast<std::uint32_t>(target));
      master->send(r);
    }
    clock.advance(3 * tt::kNanosPerMilli);
    emu.step(clock.now());
    while (!master->receive(rx, 0)) {
    }
  }
  state.SetLabel(std::to_string(drives) + " drives, 30 dynamics substeps each");
}

void BM_EmulatorCycle7Drives(benchmark::State& state) {
  cycle(state, 7);
}
void BM_EmulatorCycle1Drive(benchmark::State& state) {
  cycle(state, 1);
}
BENCHMARK(BM_EmulatorCycle7Drives);
BENCHMARK(BM_EmulatorCycle1Drive);

}  // namespace

BENCHMARK_MAIN();
