// CPU time of one servo cycle without the sleep (goal: median <= 50 us).
//  - MasterOnly: the 7 drives are a canned responder answering each SYNC with
//    7 TPDOs synchronously, so the time is the master's: drain, SYNC, 7 RPDOs
//    through the limiter and unit conversion, 7 TPDOs, safety checks.
//  - WithEmulator: the drive emulator (7 CiA 402 drives with dynamics)
//    answers inside the same thread, so its work is included.
// The reference: BM_FifteenFramesThroughSimBus, the bare cost of putting 15
// frames on the simulated bus and reading 7, measured in the same run.
#include <benchmark/benchmark.h>

#include <memory>

#include "tt/can/sim_bus.hpp"
#include "tt/canopen/cia402.hpp"
#include "tt/canopen/cob.hpp"
#include "tt/canopen/nmt.hpp"
#include "tt/canopen/pdo.hpp"
#include "tt/drive_sim/emulator.hpp"
#include "tt/servo/servo_loop.hpp"

namespace {

using namespace tt;

servo::ServoConfig benchConfig() {
  auto c = servo::loadServoConfig(std::string(TT_CONFIG_DIR) + "/can.yaml");
  c.test_duration_s = 3600;  // never runs out during the benchmark
  return c;
}

// Answers SYNC with one TPDO per node, reporting operation enabled at the
// last target received; answers SDO with a plausible reply so configure()
// passes (device type 402, CSP confirmed, everything else acknowledged).
class CannedDrives {
 public:
  CannedDrives(can::SimBus& bus, std::size_t n) : ep_(bus.connect("canned")), n_(n) {
    ep_->setHandler([this](const can::Frame& f) { onFrame(f); });
  }

 private:
  void onFrame(const can::Frame& f) {
    const auto c = canopen::classify(f);
    if (c.service == canopen::Service::nmt && f.data[0] == 0x81) {
      for (std::uint8_t i = 1; i <= n_; ++i) ep_->send(can::Frame::make(0x700 + i, {0}));
    } else if (c.service == canopen::Service::sync) {
      // As a real drive: the RPDO received before this SYNC takes effect now,
      // then the TPDO samples the state.
      for (std::uint8_t i = 1; i <= n_; ++i) {
        const auto cw = pending_cw_[i];
        if (cw == 0x0006)
          state_[i] = 0x0231;
        else if (cw == 0x0007)
          state_[i] = 0x0233;
        else if (cw == 0x000F && (state_[i] == 0x0233 || state_[i] == 0x1237))
          state_[i] = 0x1237;
        ep_->send(canopen::encodeTpdo(i, {state_[i], target_[i]}));
      }
      if (++syncs_ % 7 == 0)  // heartbeats every 21 ms, as the 20 ms producers
        for (std::uint8_t i = 1; i <= n_; ++i) ep_->send(can::Frame::make(0x700 + i, {0x05}));
    } else if (c.service == canopen::Service::rpdo1) {
      const auto cmd = canopen::decodeRpdo(f);
      target_[c.node] = cmd->target_position;
      pending_cw_[c.node] = cmd->controlword;
    } else if (c.service == canopen::Service::sdo_request) {
      can::Frame r = can::Frame::make(canopen::cob::sdoTx(c.node),
                                      {0x60, f.data[1], f.data[2], f.data[3], 0, 0, 0, 0});
      const std::uint16_t index = can::getU16(&f.data[1]);
      if (f.data[0] == 0x40) {
        r.data[0] = 0x43;
        const std::uint32_t v = index == 0x1000   ? 0x00020192U
                                : index == 0x6061 ? 8U
                                : index == 0x6041 ? 0x0250U
                                                  : 0U;
        can::putU32(&r.data[4], v);
        if (index == 0x6061) r.data[0] = 0x4F;
        if (index == 0x6041) r.data[0] = 0x4B;
      }
      ep_->send(r);
    }
  }
  std::unique_ptr<can::SimBusEndpoint> ep_;
  std::size_t n_;
  std::array<std::uint16_t, 128> state_ = [] {
    std::array<std::uint16_t, 128> a{};
    a.fill(0x0250);  // switch on disabled
    return a;
  }();
  std::array<std::uint16_t, 128> pending_cw_{};
  std::array<std::int32_t, 128> target_{};
  std::uint64_t syncs_ = 0;
};

void BM_CycleMasterOnly(benchmark::State& state) {
  const auto config = benchConfig();
  ManualClock clock(kNanosPerSecond);
  can::SimBus bus(can::SimBus::Options{8192, &clock});
  auto master = bus.connect("master");
  CannedDrives drives(bus, config.joint_count);
  auto source = servo::JointTrajectoryStreamer::testTrajectory(config);
  servo::ServoLoop loop(config, *master, source);
  if (!loop.configure().ok) state.SkipWithError("start-up failed");
  for (int k = 0; k < 20 && loop.state() != servo::ServoState::running; ++k) {
    clock.advance(config.period);
    loop.cycle(clock.now());
  }
  if (loop.state() != servo::ServoState::running) state.SkipWithError("not running");
  for (auto _ : state) {
    clock.advance(config.period);
    loop.cycle(clock.now());
  }
  if (loop.state() != servo::ServoState::running) state.SkipWithError(loop.describeStop().c_str());
  const auto s = loop.stats().compute.summary();
  state.counters["median_us"] = static_cast<double>(s.p50) * 1e-3;
  state.counters["p99_us"] = static_cast<double>(s.p99) * 1e-3;
}
BENCHMARK(BM_CycleMasterOnly)->Unit(benchmark::kMicrosecond);

void BM_CycleWithEmulator(benchmark::State& state) {
  const auto config = benchConfig();
  ManualClock clock(kNanosPerSecond);
  can::SimBus bus(can::SimBus::Options{8192, &clock});
  auto master = bus.connect("master");
  auto drives_ep = bus.connect("drives");
  drive_sim::EmulatorConfig ec;
  for (std::size_t i = 0; i < config.joint_count; ++i) {
    drive_sim::DriveConfig d;
    d.node_id = config.joints[i].node_id;
    d.joint.gear_ratio = config.joints[i].scale.gear_ratio;
    d.joint.counts_per_rev = static_cast<std::int64_t>(config.joints[i].scale.counts_per_motor_rev);
    d.initial_joint_angle_rad = 0.5 * (config.joints[i].min_rad + config.joints[i].max_rad);
    ec.drives.push_back(d);
  }
  drive_sim::DriveEmulator emu(ec, *drives_ep);
  drives_ep->setHandler([&](const can::Frame& f) { emu.handle(f, f.timestamp); });
  emu.powerOn(clock.now());
  auto source = servo::JointTrajectoryStreamer::testTrajectory(config);
  servo::ServoLoop loop(config, *master, source);
  if (!loop.configure().ok) state.SkipWithError("start-up failed");
  for (int k = 0; k < 20 && loop.state() != servo::ServoState::running; ++k) {
    clock.advance(config.period);
    emu.step(clock.now());
    loop.cycle(clock.now());
  }
  for (auto _ : state) {
    clock.advance(config.period);
    emu.step(clock.now());
    loop.cycle(clock.now());
  }
  if (loop.state() != servo::ServoState::running) state.SkipWithError(loop.describeStop().c_str());
  const auto s = loop.stats().compute.summary();
  state.counters["median_us"] = static_cast<double>(s.p50) * 1e-3;
}
BENCHMARK(BM_CycleWithEmulator)->Unit(benchmark::kMicrosecond);

void BM_FifteenFramesThroughSimBus(benchmark::State& state) {
  can::SimBus bus;
  auto a = bus.connect();
  auto b = bus.connect();
  can::Frame f = canopen::encodeRpdo(1, {0x0F, 1234});
  can::Frame in;
  for (auto _ : state) {
    for (int i = 0; i < 15; ++i) a->send(f);
    for (int i = 0; i < 15; ++i) b->receive(in, 0);
    benchmark::DoNotOptimize(in);
  }
}
BENCHMARK(BM_FifteenFramesThroughSimBus)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
