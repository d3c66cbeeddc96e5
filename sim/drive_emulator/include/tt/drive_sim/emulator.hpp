// N emulated CiA 402 drives sharing one CAN bus, plus a fault-injection
// schedule. Two ways to drive it:
//  - queued: call poll(now) regularly; it drains the bus and steps the drives
//    (the drive_emulator executable does this in real time on SocketCAN);
//  - synchronous, for deterministic single-threaded tests on tt::can::SimBus:
//      auto ep = bus.connect("drives");
//      DriveEmulator emu(config, *ep);
//      ep->setHandler([&](const can::Frame& f) { emu.handle(f, f.timestamp); });
//      emu.powerOn(clock.now());
//    and call emu.step(clock.now()) once per cycle (heartbeats, dynamics).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tt/can/bus.hpp"
#include "tt/drive_sim/drive.hpp"

namespace tt::drive_sim {

enum class FaultKind : std::uint8_t {
  silent,      // the node neither sends nor receives (cable cut, power lost)
  tpdo_delay,  // synchronous TPDOs leave `delay` after their SYNC
  tpdo_drop,   // synchronous TPDOs are not sent
  fault,       // the drive raises fault `code` (EMCY, fault reaction, fault)
};
std::string_view toString(FaultKind k) noexcept;

struct FaultInjection {
  std::uint8_t node = 1;
  FaultKind kind = FaultKind::fault;
  Nanos at = 0;                       // after powerOn
  Nanos duration = 0;                 // silent, tpdo_delay, tpdo_drop: 0 = to the end
  Nanos delay = 0;                    // tpdo_delay
  std::uint16_t code = kEmcyGeneric;  // fault
};

struct EmulatorConfig {
  std::vector<DriveConfig> drives;
  std::vector<FaultInjection> faults;
  std::string interface = "vcan0";     // for the executable
  Nanos poll_period = kNanosPerMilli;  // executable: longest wait between steps
};

class DriveEmulator {
 public:
  /// Throws std::invalid_argument on duplicate node ids or a fault naming an
  /// absent node.
  DriveEmulator(const EmulatorConfig& config, can::Bus& bus);

  /// Powers every drive on (boot-up messages); the fault schedule starts.
  void powerOn(Nanos now) noexcept;
  /// Hands one received frame to every drive.
  void handle(const can::Frame& frame, Nanos now) noexcept;
  /// Advances every drive and the fault schedule to `now`.
  void step(Nanos now) noexcept;
  /// Receives every frame waiting on the bus (handled at `now`), then steps.
  /// Returns the number of frames handled.
  std::size_t poll(Nanos now) noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return drives_.size(); }
  /// The drive with this node id; nullptr if absent.
  [[nodiscard]] Drive* find(std::uint8_t node) noexcept;
  [[nodiscard]] const Drive* find(std::uint8_t node) const noexcept;
  [[nodiscard]] Drive& at(std::size_t i) noexcept { return *drives_[i]; }
  [[nodiscard]] const Drive& at(std::size_t i) const noexcept { return *drives_[i]; }
  /// Bus receive errors other than timeouts seen by poll().
  [[nodiscard]] std::uint64_t receiveErrors() const noexcept { return receive_errors_; }

 private:
  struct Scheduled {
    FaultInjection fault;
    bool started = false;
    bool ended = false;
  };
  void applySchedule(Nanos now) noexcept;

  can::Bus& bus_;
  std::vector<std::unique_ptr<Drive>> drives_;
  std::vector<Scheduled> schedule_;
  Nanos start_ = 0;
  bool powered_ = false;
  std::uint64_t receive_errors_ = 0;
};

}  // namespace tt::drive_sim
