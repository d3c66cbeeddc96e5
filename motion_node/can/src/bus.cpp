#include "tt/can/bus.hpp"

#include <string>

namespace tt::can {
namespace {

class BusCategory final : public std::error_category {
 public:
  [[nodiscard]] const char* name() const noexcept override { return "tt.can"; }
  [[nodiscard]] std::string message(int value) const override {
    switch (static_cast<BusErrc>(value)) {
      case BusErrc::timeout:
        return "no CAN frame within the timeout";
      case BusErrc::tx_buffer_full:
        return "CAN transmit queue full (ENOBUFS)";
      case BusErrc::bus_off:
        return "CAN controller is bus-off";
      case BusErrc::error_frame:
        return "CAN error frame received";
      case BusErrc::rx_overflow:
        return "CAN receive queue overflowed, frames dropped";
      case BusErrc::invalid_frame:
        return "invalid CAN frame (id, dlc or flags)";
      case BusErrc::closed:
        return "CAN bus closed";
      case BusErrc::interface_not_found:
        return "no such CAN interface";
    }
    return "unknown CAN bus error " + std::to_string(value);
  }
};

}  // namespace

const std::error_category& busCategory() noexcept {
  static const BusCategory category;
  return category;
}

std::error_code make_error_code(BusErrc e) noexcept {
  return {static_cast<int>(e), busCategory()};
}

}  // namespace tt::can
