// CiA 301 emergency messages (0x080+id): error code, error register 0x1001,
// manufacturer bytes; decoded to words for the state report.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "tt/can/frame.hpp"

namespace tt::canopen {

/// Bits of the error register (object 0x1001).
namespace error_register {
constexpr std::uint8_t kGeneric = 0x01;
constexpr std::uint8_t kCurrent = 0x02;
constexpr std::uint8_t kVoltage = 0x04;
constexpr std::uint8_t kTemperature = 0x08;
constexpr std::uint8_t kCommunication = 0x10;
constexpr std::uint8_t kDeviceProfile = 0x20;
constexpr std::uint8_t kManufacturer = 0x80;
}  // namespace error_register

struct Emcy {
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> manufacturer{};
  /// Error code 0x0000 is "error reset or no error": the drive reports that
  /// its errors are cleared, not a new fault.
  [[nodiscard]] bool isReset() const noexcept { return error_code == 0; }
};

/// nullopt unless the frame carries the 8 bytes of an EMCY.
std::optional<Emcy> parseEmcy(const can::Frame& f) noexcept;

/// The set bits of an error register in words, e.g. "generic, current".
std::string describeErrorRegister(std::uint8_t reg);
/// The class of an error code (CiA 301 table 21, with the CiA 402 codes we
/// meet), e.g. 0x8611 -> "following error".
std::string_view errorCodeText(std::uint16_t code) noexcept;
/// Whole EMCY for the state report: "EMCY 0x2310 (continuous over-current),
/// error register 0x03 (generic, current)".
std::string describeEmcy(const Emcy& e);

}  // namespace tt::canopen
