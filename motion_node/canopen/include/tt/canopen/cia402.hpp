// CiA 402 drive profile: the power state machine as the statusword 0x6041
// shows it, the controlword 0x6040 commands that move it, and the step
// towards "operation enabled" the master takes each cycle.
#pragma once

#include <cstdint>
#include <string_view>

namespace tt::canopen::cia402 {

enum class PowerState {
  not_ready_to_switch_on,
  switch_on_disabled,
  ready_to_switch_on,
  switched_on,
  operation_enabled,
  quick_stop_active,
  fault_reaction_active,
  fault,
};

/// Decodes the state bits of the statusword (CiA 402 table 30):
///   xxxx xxxx x0xx 0000  not ready to switch on
///   xxxx xxxx x1xx 0000  switch on disabled
///   xxxx xxxx x01x 0001  ready to switch on
///   xxxx xxxx x01x 0011  switched on
///   xxxx xxxx x01x 0111  operation enabled
///   xxxx xxxx x00x 0111  quick stop active
///   xxxx xxxx x0xx 1111  fault reaction active
///   xxxx xxxx x0xx 1000  fault
/// Any other pattern is not a state of the profile: decodes to fault, so a
/// corrupt statusword can never look healthy.
constexpr PowerState decodeStatusword(std::uint16_t sw) noexcept {
  const std::uint16_t low = sw & 0x4F;     // bits 0-3 and 6
  const std::uint16_t low_qs = sw & 0x6F;  // plus bit 5 (quick stop)
  if (low == 0x00) return PowerState::not_ready_to_switch_on;
  if (low == 0x40) return PowerState::switch_on_disabled;
  if (low_qs == 0x21) return PowerState::ready_to_switch_on;
  if (low_qs == 0x23) return PowerState::switched_on;
  if (low_qs == 0x27) return PowerState::operation_enabled;
  if (low_qs == 0x07) return PowerState::quick_stop_active;
  if (low == 0x0F) return PowerState::fault_reaction_active;
  if (low == 0x08) return PowerState::fault;
  return PowerState::fault;
}

/// True for exactly the patterns of the table above (not the fallback).
constexpr bool isDefinedStatusword(std::uint16_t sw) noexcept {
  const std::uint16_t low = sw & 0x4F;
  const std::uint16_t low_qs = sw & 0x6F;
  return low == 0x00 || low == 0x40 || low_qs == 0x21 || low_qs == 0x23 || low_qs == 0x27 ||
         low_qs == 0x07 || low == 0x0F || low == 0x08;
}

namespace statusword {
constexpr std::uint16_t kFault = 1U << 3;
constexpr std::uint16_t kVoltageEnabled = 1U << 4;
constexpr std::uint16_t kQuickStop = 1U << 5;  // 0 = quick stop active
constexpr std::uint16_t kWarning = 1U << 7;
constexpr std::uint16_t kRemote = 1U << 9;
constexpr std::uint16_t kTargetReached = 1U << 10;
constexpr std::uint16_t kInternalLimit = 1U << 11;
constexpr std::uint16_t kFollowingCommand = 1U << 12;  // CSP: drive follows the target
constexpr std::uint16_t kFollowingError = 1U << 13;    // CSP
}  // namespace statusword

/// Controlword commands (CiA 402 table 28; bits 0-3 and 7).
namespace controlword {
constexpr std::uint16_t kShutdown = 0x0006;
constexpr std::uint16_t kSwitchOn = 0x0007;
constexpr std::uint16_t kEnableOperation = 0x000F;
constexpr std::uint16_t kDisableVoltage = 0x0000;
constexpr std::uint16_t kQuickStop = 0x0002;
constexpr std::uint16_t kDisableOperation = 0x0007;
constexpr std::uint16_t kFaultReset = 0x0080;  // acts on the rising edge of bit 7
}  // namespace controlword

/// The controlword that moves a drive in `state` one transition towards
/// operation enabled. `previous` is the controlword sent last: a fault reset
/// needs a rising edge of bit 7, so after sending it once the step sends
/// 0x0000 before sending it again. With `allow_fault_reset` false a faulted
/// drive is held with "disable voltage".
constexpr std::uint16_t stepTowardEnabled(PowerState state, std::uint16_t previous,
                                          bool allow_fault_reset) noexcept {
  switch (state) {
    case PowerState::not_ready_to_switch_on:
    case PowerState::fault_reaction_active:
      return controlword::kDisableVoltage;  // the drive moves on by itself
    case PowerState::switch_on_disabled:
      return controlword::kShutdown;  // transition 2
    case PowerState::ready_to_switch_on:
      return controlword::kSwitchOn;  // transition 3
    case PowerState::switched_on:
    case PowerState::operation_enabled:
      return controlword::kEnableOperation;  // transition 4 / stay
    case PowerState::quick_stop_active:
      return controlword::kDisableVoltage;  // transition 12 to switch on disabled
    case PowerState::fault:
      if (!allow_fault_reset) return controlword::kDisableVoltage;
      return (previous & controlword::kFaultReset) ? controlword::kDisableVoltage
                                                   : controlword::kFaultReset;  // 15
  }
  return controlword::kDisableVoltage;
}

std::string_view toString(PowerState s) noexcept;

/// Modes of operation (0x6060 / 0x6061).
constexpr std::int8_t kModeCyclicSyncPosition = 8;

}  // namespace tt::canopen::cia402
