#include "tt/canopen/emcy.hpp"

#include <fmt/format.h>

namespace tt::canopen {

std::optional<Emcy> parseEmcy(const can::Frame& f) noexcept {
  if (f.dlc != 8 || f.rtr) return std::nullopt;
  Emcy e;
  e.error_code = can::getU16(&f.data[0]);
  e.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) e.manufacturer[i] = f.data[3 + i];
  return e;
}

std::string describeErrorRegister(std::uint8_t reg) {
  static constexpr std::pair<std::uint8_t, const char*> kBits[] = {
      {error_register::kGeneric, "generic"},
      {error_register::kCurrent, "current"},
      {error_register::kVoltage, "voltage"},
      {error_register::kTemperature, "temperature"},
      {error_register::kCommunication, "communication"},
      {error_register::kDeviceProfile, "device profile specific"},
      {0x40, "reserved bit 6"},
      {error_register::kManufacturer, "manufacturer specific"},
  };
  std::string out;
  for (const auto& [bit, name] : kBits) {
    if (!(reg & bit)) continue;
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out.empty() ? "no error" : out;
}

std::string_view errorCodeText(std::uint16_t code) noexcept {
  switch (code) {  // specific codes first
    case 0x0000:
      return "error reset or no error";
    case 0x2310:
      return "continuous over-current";
    case 0x3210:
      return "DC link over-voltage";
    case 0x3220:
      return "DC link under-voltage";
    case 0x4310:
      return "drive over-temperature";
    case 0x5530:
      return "EEPROM error";
    case 0x7305:
      return "incremental sensor fault";
    case 0x8110:
      return "CAN overrun (objects lost)";
    case 0x8120:
      return "CAN in error passive mode";
    case 0x8130:
      return "life guard or heartbeat error";
    case 0x8140:
      return "recovered from bus-off";
    case 0x8210:
      return "PDO not processed due to length error";
    case 0x8250:
      return "RPDO timeout";
    case 0x8400:
      return "velocity speed controller";
    case 0x8611:
      return "following error";
    case 0x8612:
      return "reference limit";
    case 0xFF00:
      return "device specific";
    default:
      break;
  }
  switch (code >> 12) {
    case 0x1:
      return "generic error";
    case 0x2:
      return "current";
    case 0x3:
      return "voltage";
    case 0x4:
      return "temperature";
    case 0x5:
      return "device hardware";
    case 0x6:
      return "device software";
    case 0x7:
      return "additional modules";
    case 0x8:
      return "monitoring";
    case 0x9:
      return "external error";
    case 0xF:
      return code >= 0xFF00 ? "device specific" : "additional functions";
    default:
      return "unknown error code";
  }
}

std::string describeEmcy(const Emcy& e) {
  return fmt::format("EMCY 0x{:04X} ({}), error register 0x{:02X} ({})", e.error_code,
                     errorCodeText(e.error_code), e.error_register,
                     describeErrorRegister(e.error_register));
}

}  // namespace tt::canopen
