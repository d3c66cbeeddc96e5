#include "tt/canopen/cia402.hpp"
#include "tt/canopen/nmt.hpp"

namespace tt::canopen {

std::string_view toString(NmtState s) noexcept {
  switch (s) {
    case NmtState::boot_up:
      return "boot-up";
    case NmtState::stopped:
      return "stopped";
    case NmtState::operational:
      return "operational";
    case NmtState::pre_operational:
      return "pre-operational";
  }
  return "unknown";
}

namespace cia402 {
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
  return "unknown";
}
}  // namespace cia402

}  // namespace tt::canopen
