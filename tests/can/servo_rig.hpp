// A deterministic single-threaded rig for servo tests: the servo loop and the
// drive emulator (tt_drive_sim) on one SimBus stamped by a ManualClock; the
// drives answer synchronously inside each send, and every frame is tapped.
#pragma once

#include <memory>
#include <vector>

#include "tt/can/sim_bus.hpp"
#include "tt/drive_sim/emulator.hpp"
#include "tt/servo/servo_config.hpp"
#include "tt/servo/servo_loop.hpp"

namespace tt::servo::testing {

inline ServoConfig defaultConfig() {
  return loadServoConfig(std::string(TT_CONFIG_DIR) + "/can.yaml");
}

inline drive_sim::EmulatorConfig emulatorFor(const ServoConfig& c) {
  drive_sim::EmulatorConfig e;
  for (std::size_t i = 0; i < c.joint_count; ++i) {
    drive_sim::DriveConfig d;
    d.node_id = c.joints[i].node_id;
    d.joint.gear_ratio = c.joints[i].scale.gear_ratio;
    d.joint.counts_per_rev = static_cast<std::int64_t>(c.joints[i].scale.counts_per_motor_rev);
    // Start inside every joint's range (the elbow's starts at 0).
    d.initial_joint_angle_rad = 0.5 * (c.joints[i].min_rad + c.joints[i].max_rad);
    e.drives.push_back(d);
  }
  return e;
}

class ServoRig {
 public:
  ServoRig(const ServoConfig& config, const drive_sim::EmulatorConfig& emu_config,
           ReferenceSource& source, std::size_t log_capacity = 200000)
      : config_(config),
        bus_(can::SimBus::Options{8192, &clock_}),
        master_(bus_.connect("master")),
        drives_ep_(bus_.connect("drives")),
        emu_(emu_config, *drives_ep_),
        loop_(config, *master_, source) {
    log_.reserve(log_capacity);
    bus_.setTap([this](const can::Frame& f) {
      if (log_.size() < log_.capacity()) log_.push_back(f);
    });
    drives_ep_->setHandler([this](const can::Frame& f) { emu_.handle(f, f.timestamp); });
    emu_.powerOn(clock_.now());
  }

  /// Advances one period: the drives' physics and heartbeats, then one cycle.
  void cycle() {
    clock_.advance(config_.period);
    emu_.step(clock_.now());
    loop_.cycle(clock_.now());
  }
  /// Cycles until the loop is running (or `max` cycles); returns the count.
  int cycleUntilRunning(int max = 200) {
    int n = 0;
    while (loop_.state() == ServoState::enabling && n < max) {
      cycle();
      ++n;
    }
    return n;
  }

  ManualClock& clock() { return clock_; }
  ServoLoop& loop() { return loop_; }
  drive_sim::DriveEmulator& emulator() { return emu_; }
  const std::vector<can::Frame>& log() const { return log_; }
  /// Number of SYNC frames on the bus so far.
  [[nodiscard]] std::size_t syncCount() const {
    std::size_t n = 0;
    for (const auto& f : log_) n += f.id == 0x080 ? 1 : 0;
    return n;
  }

 private:
  ServoConfig config_;
  ManualClock clock_{kNanosPerSecond};
  can::SimBus bus_;
  std::unique_ptr<can::SimBusEndpoint> master_;
  std::unique_ptr<can::SimBusEndpoint> drives_ep_;
  drive_sim::DriveEmulator emu_;
  ServoLoop loop_;
  std::vector<can::Frame> log_;
};

}  // namespace tt::servo::testing
