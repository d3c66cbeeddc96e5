#include "tt/drive_sim/power_state_machine.hpp"

namespace tt::drive_sim {

std::string_view toString(PowerState s) noexcept {
  switch (s) {
    case PowerState::not_ready_to_switch_on:
      return "not ready to switch on";
    case PowerState::switch_on_disabled:
      return "switch on disabled";
    case PowerState::ready_to_switch_on:
      return "ready to switch on";
    case PowerState::switched_on:
      return "switched on";
    case PowerState::operation_enabled:
      return "operation enabled";
    case PowerState::quick_stop_active:
      return "quick stop active";
    case PowerState::fault_reaction_active:
      return "fault reaction active";
    case PowerState::fault:
      return "fault";
  }
  return "?";
}

PowerState decodeStatusword(std::uint16_t sw) noexcept {
  if ((sw & 0x4F) == 0x00) return PowerState::not_ready_to_switch_on;
  if ((sw & 0x4F) == 0x40) return PowerState::switch_on_disabled;
  if ((sw & 0x6F) == 0x21) return PowerState::ready_to_switch_on;
  if ((sw & 0x6F) == 0x23) return PowerState::switched_on;
  if ((sw & 0x6F) == 0x27) return PowerState::operation_enabled;
  if ((sw & 0x6F) == 0x07) return PowerState::quick_stop_active;
  if ((sw & 0x4F) == 0x0F) return PowerState::fault_reaction_active;
  if ((sw & 0x4F) == 0x08) return PowerState::fault;
  return PowerState::not_ready_to_switch_on;  // no valid pattern: treat as not ready
}

namespace {

enum class Command { disable_voltage, quick_stop, shutdown, switch_on, enable_operation };

// CiA 402 table 28; bit 7 (fault reset) is handled separately.
Command decode(std::uint16_t cw) noexcept {
  if ((cw & kCwEnableVoltage) == 0) return Command::disable_voltage;
  if ((cw & kCwQuickStop) == 0) return Command::quick_stop;
  if ((cw & kCwSwitchOn) == 0) return Command::shutdown;
  if ((cw & kCwEnableOperation) == 0) return Command::switch_on;
  return Command::enable_operation;
}

}  // namespace

void PowerStateMachine::go(PowerState next, int transition) noexcept {
  state_ = next;
  last_transition_ = transition;
}

void PowerStateMachine::reset() noexcept {
  fault_reset_bit_ = false;
  go(PowerState::not_ready_to_switch_on, 0);
}

void PowerStateMachine::initialised() noexcept {
  if (state_ == PowerState::not_ready_to_switch_on) go(PowerState::switch_on_disabled, 1);
}

bool PowerStateMachine::applyControlword(std::uint16_t cw) noexcept {
  const PowerState before = state_;
  const bool reset_bit = (cw & kCwFaultReset) != 0;
  const bool reset_edge = reset_bit && !fault_reset_bit_;
  fault_reset_bit_ = reset_bit;
  const Command c = decode(cw);
  switch (state_) {
    case PowerState::not_ready_to_switch_on:
    case PowerState::fault_reaction_active:
      break;  // the controlword has no effect here
    case PowerState::fault:
      if (reset_edge) go(PowerState::switch_on_disabled, 15);
      break;
    case PowerState::switch_on_disabled:
      if (c == Command::shutdown) go(PowerState::ready_to_switch_on, 2);
      break;
    case PowerState::ready_to_switch_on:
      if (c == Command::switch_on) {
        go(PowerState::switched_on, 3);
      } else if (c == Command::enable_operation) {
        go(PowerState::operation_enabled, 4);  // 3 and 4 in one step
      } else if (c == Command::disable_voltage || c == Command::quick_stop) {
        go(PowerState::switch_on_disabled, 7);
      }
      break;
    case PowerState::switched_on:
      if (c == Command::enable_operation) {
        go(PowerState::operation_enabled, 4);
      } else if (c == Command::shutdown) {
        go(PowerState::ready_to_switch_on, 6);
      } else if (c == Command::disable_voltage || c == Command::quick_stop) {
        go(PowerState::switch_on_disabled, 10);
      }
      break;
    case PowerState::operation_enabled:
      if (c == Command::switch_on) {
        go(PowerState::switched_on, 5);
      } else if (c == Command::shutdown) {
        go(PowerState::ready_to_switch_on, 8);
      } else if (c == Command::disable_voltage) {
        go(PowerState::switch_on_disabled, 9);
      } else if (c == Command::quick_stop) {
        go(PowerState::quick_stop_active, 11);
        if (quick_stop_option_ == 0) quickStopComplete();
      }
      break;
    case PowerState::quick_stop_active:
      if (c == Command::disable_voltage) {
        go(PowerState::switch_on_disabled, 12);
      } else if (c == Command::enable_operation && quick_stop_option_ >= 5) {
        go(PowerState::operation_enabled, 16);
      }
      break;
  }
  return state_ != before;
}

void PowerStateMachine::raiseFault() noexcept {
  if (state_ == PowerState::fault || state_ == PowerState::fault_reaction_active) return;
  go(PowerState::fault_reaction_active, 13);
}

void PowerStateMachine::faultReactionComplete() noexcept {
  if (state_ == PowerState::fault_reaction_active) go(PowerState::fault, 14);
}

void PowerStateMachine::quickStopComplete() noexcept {
  if (state_ == PowerState::quick_stop_active && quick_stop_option_ <= 4) {
    go(PowerState::switch_on_disabled, 12);
  }
}

bool PowerStateMachine::powered() const noexcept {
  return state_ == PowerState::operation_enabled || state_ == PowerState::quick_stop_active ||
         state_ == PowerState::fault_reaction_active;
}

std::uint16_t PowerStateMachine::statusword() const noexcept {
  std::uint16_t sw = kSwRemote;
  switch (state_) {
    case PowerState::not_ready_to_switch_on:
      break;
    case PowerState::switch_on_disabled:
      sw |= kSwSwitchOnDisabled;
      break;
    case PowerState::ready_to_switch_on:
      sw |= kSwQuickStop | kSwVoltageEnabled | kSwReadyToSwitchOn;
      break;
    case PowerState::switched_on:
      sw |= kSwQuickStop | kSwVoltageEnabled | kSwReadyToSwitchOn | kSwSwitchedOn;
      break;
    case PowerState::operation_enabled:
      sw |= kSwQuickStop | kSwVoltageEnabled | kSwReadyToSwitchOn | kSwSwitchedOn |
            kSwOperationEnabled;
      break;
    case PowerState::quick_stop_active:
      sw |= kSwVoltageEnabled | kSwReadyToSwitchOn | kSwSwitchedOn | kSwOperationEnabled;
      break;
    case PowerState::fault_reaction_active:
      sw |= kSwVoltageEnabled | kSwReadyToSwitchOn | kSwSwitchedOn | kSwOperationEnabled | kSwFault;
      break;
    case PowerState::fault:
      sw |= kSwFault;
      break;
  }
  return sw;
}

}  // namespace tt::drive_sim
