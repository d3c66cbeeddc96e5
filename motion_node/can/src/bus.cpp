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

std::error_code Bus::sendBatch(std::span<const Frame> frames, std::size_t& sent) noexcept {
  sent = 0;
  for (const Frame& f : frames) {
    if (const std::error_code ec = send(f)) return ec;
    ++sent;
  }
  return {};
}

std::error_code Bus::receiveBatch(std::span<Frame> out, Nanos timeout,
                                  std::size_t& count) noexcept {
  count = 0;
  std::error_code result;
  while (count < out.size()) {
    const std::error_code ec = receive(out[count], count == 0 ? timeout : 0);
    if (ec == BusErrc::timeout) break;
    if (ec == BusErrc::error_frame || ec == BusErrc::bus_off) {
      if (result != BusErrc::bus_off) result = ec;
      ++count;
      continue;
    }
    if (ec) return ec;
    ++count;
  }
  if (count == 0) return BusErrc::timeout;
  return result;
}

}  // namespace tt::can
