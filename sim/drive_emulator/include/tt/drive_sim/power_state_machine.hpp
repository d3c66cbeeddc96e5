// The CiA 402 power drive system state machine (CiA 402-2 section 8.1.3):
// eight states, transitions 0-16 driven by the controlword 0x6040, faults and
// the completion of quick stop and fault reaction; the statusword 0x6041 bits
// that encode the state. Pure logic, no time, no allocation.
#pragma once

#include <cstdint>
#include <string_view>

namespace tt::drive_sim {

enum class PowerState : std::uint8_t {
  not_ready_to_switch_on,
  switch_on_disabled,
  ready_to_switch_on,
  switched_on,
  operation_enabled,
  quick_stop_active,
  fault_reaction_active,
  fault,
};

std::string_view toString(PowerState s) noexcept;

// Controlword bits.
constexpr std::uint16_t kCwSwitchOn = 1u << 0;
constexpr std::uint16_t kCwEnableVoltage = 1u << 1;
constexpr std::uint16_t kCwQuickStop = 1u << 2;  // active low
constexpr std::uint16_t kCwEnableOperation = 1u << 3;
constexpr std::uint16_t kCwFaultReset = 1u << 7;
constexpr std::uint16_t kCwHalt = 1u << 8;

// Statusword bits.
constexpr std::uint16_t kSwReadyToSwitchOn = 1u << 0;
constexpr std::uint16_t kSwSwitchedOn = 1u << 1;
constexpr std::uint16_t kSwOperationEnabled = 1u << 2;
constexpr std::uint16_t kSwFault = 1u << 3;
constexpr std::uint16_t kSwVoltageEnabled = 1u << 4;
constexpr std::uint16_t kSwQuickStop = 1u << 5;  // 0 = quick stop active
constexpr std::uint16_t kSwSwitchOnDisabled = 1u << 6;
constexpr std::uint16_t kSwWarning = 1u << 7;
constexpr std::uint16_t kSwRemote = 1u << 9;
constexpr std::uint16_t kSwTargetReached = 1u << 10;
constexpr std::uint16_t kSwInternalLimit = 1u << 11;
constexpr std::uint16_t kSwDriveFollowsTarget = 1u << 12;  // CSP: target position followed
constexpr std::uint16_t kSwFollowingError = 1u << 13;

/// The state the statusword encodes, using the masks of CiA 402 table 30.
PowerState decodeStatusword(std::uint16_t statusword) noexcept;

class PowerStateMachine {
 public:
  /// Quick stop option code 0x605A: 0 disable drive at once; 1-4 ramp down
  /// and go to switch on disabled; 5-8 ramp down and stay in quick stop.
  void setQuickStopOption(std::int16_t code) noexcept { quick_stop_option_ = code; }

  /// Transition 0 (power on / application reset): not ready to switch on.
  void reset() noexcept;
  /// Transition 1: initialisation done, to switch on disabled.
  void initialised() noexcept;
  /// Applies a controlword; returns true if the state changed.
  bool applyControlword(std::uint16_t controlword) noexcept;
  /// Transition 13: a fault was detected (in any state but fault).
  void raiseFault() noexcept;
  /// Transition 14: the fault reaction finished.
  void faultReactionComplete() noexcept;
  /// Transition 12 for quick stop option codes 1-4 once the ramp ended (and
  /// at once for 0); nothing for 5-8.
  void quickStopComplete() noexcept;

  [[nodiscard]] PowerState state() const noexcept { return state_; }
  /// The number (0-16) of the last transition taken, -1 before the first.
  [[nodiscard]] int lastTransition() const noexcept { return last_transition_; }
  /// Drive power stage on (the motor is controlled).
  [[nodiscard]] bool powered() const noexcept;
  /// Bits 0-6 and 9 of the statusword for the current state.
  [[nodiscard]] std::uint16_t statusword() const noexcept;

 private:
  void go(PowerState next, int transition) noexcept;

  PowerState state_ = PowerState::not_ready_to_switch_on;
  int last_transition_ = -1;
  std::int16_t quick_stop_option_ = 2;
  bool fault_reset_bit_ = false;  // previous controlword bit 7, for the edge
};

}  // namespace tt::drive_sim
