// CiA 301 SDO client: expedited and segmented download (write) and upload
// (read), with timeouts and abort codes decoded to text. Blocking; used at
// start-up and by tools, never inside the servo cycle.
//
//   SdoClient sdo(bus, /*node=*/3, tt::fromMillis(100));
//   if (auto ec = sdo.write<std::int8_t>(0x6060, 0, 8)) log(sdo.lastError());
//   std::int8_t mode = 0;
//   sdo.read(0x6061, 0, mode);
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "tt/can/bus.hpp"
#include "tt/core/time.hpp"

namespace tt::canopen {

enum class SdoErrc {
  timeout = 1,       // no response within the timeout (client sent abort 0x05040000)
  aborted,           // the server aborted; lastAbortCode() says why
  protocol,          // unexpected response (client sent abort)
  size_mismatch,     // the object's size is not the size asked for
  buffer_too_small,  // upload larger than the caller's buffer
  bus,               // the bus refused to send
};

}  // namespace tt::canopen

template <>
struct std::is_error_code_enum<tt::canopen::SdoErrc> : std::true_type {};

namespace tt::canopen {

const std::error_category& sdoCategory() noexcept;
std::error_code make_error_code(SdoErrc e) noexcept;

/// CiA 301 abort code in words ("object does not exist in the object
/// dictionary"); "unknown abort code" for codes outside the standard table.
std::string_view sdoAbortText(std::uint32_t code) noexcept;

/// Abort codes the client itself sends.
namespace abort_code {
constexpr std::uint32_t kToggleBit = 0x05030000;
constexpr std::uint32_t kTimeout = 0x05040000;
constexpr std::uint32_t kBadCommand = 0x05040001;
}  // namespace abort_code

class SdoClient {
 public:
  /// Frames on the bus that are not this node's SDO responses go here (so a
  /// boot-up, heartbeat or EMCY received during a transfer is not lost).
  using OtherFrameHandler = std::function<void(const can::Frame&)>;

  SdoClient(can::Bus& bus, std::uint8_t node, Nanos timeout) noexcept
      : bus_(bus), node_(node), timeout_(timeout) {}

  void setOtherFrameHandler(OtherFrameHandler handler) { other_ = std::move(handler); }
  [[nodiscard]] std::uint8_t node() const noexcept { return node_; }

  /// Writes `data` to index:sub (expedited up to 4 bytes, else segmented).
  std::error_code download(std::uint16_t index, std::uint8_t sub,
                           std::span<const std::uint8_t> data);
  /// Reads index:sub into `out`; `size` receives the object's size.
  std::error_code upload(std::uint16_t index, std::uint8_t sub, std::span<std::uint8_t> out,
                         std::size_t& size);

  /// Typed write of an integer object (little endian, its natural size).
  template <typename T>
  requires std::is_integral_v<T> std::error_code write(std::uint16_t index, std::uint8_t sub,
                                                       T value) {
    std::uint8_t bytes[sizeof(T)];
    auto u = static_cast<std::make_unsigned_t<T>>(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) bytes[i] = static_cast<std::uint8_t>(u >> (8 * i));
    return download(index, sub, bytes);
  }
  /// Typed read; the object must have exactly sizeof(T) bytes.
  template <typename T>
  requires std::is_integral_v<T> std::error_code read(std::uint16_t index, std::uint8_t sub,
                                                      T& value) {
    std::uint8_t bytes[sizeof(T)] = {};
    std::size_t size = 0;
    if (auto ec = upload(index, sub, bytes, size)) return ec;
    if (size != sizeof(T)) {
      noteError(
          index, sub, "read",
          "object has " + std::to_string(size) + " bytes, expected " + std::to_string(sizeof(T)));
      return SdoErrc::size_mismatch;
    }
    std::make_unsigned_t<T> u = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      u = static_cast<std::make_unsigned_t<T>>(
          u | (static_cast<std::make_unsigned_t<T>>(bytes[i]) << (8 * i)));
    }
    value = static_cast<T>(u);
    return {};
  }

  /// The server's abort code of the last failed transfer (0 if none).
  [[nodiscard]] std::uint32_t lastAbortCode() const noexcept { return last_abort_; }
  /// The last failure in words, naming node, object and cause, e.g.
  /// "node 3 SDO write 0x6060:00 aborted by the drive: 0x06090030 (invalid
  /// value for parameter)".
  [[nodiscard]] const std::string& lastError() const noexcept { return last_error_; }

 private:
  std::error_code request(const can::Frame& req, can::Frame& resp, std::uint16_t index,
                          std::uint8_t sub, const char* op);
  std::error_code checkAbort(const can::Frame& resp, std::uint16_t index, std::uint8_t sub,
                             const char* op);
  std::error_code protocolError(std::uint16_t index, std::uint8_t sub, const char* op,
                                std::uint32_t code, const std::string& what);
  void sendAbort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept;
  void noteError(std::uint16_t index, std::uint8_t sub, const char* op, const std::string& what);

  can::Bus& bus_;
  std::uint8_t node_;
  Nanos timeout_;
  OtherFrameHandler other_;
  std::uint32_t last_abort_ = 0;
  std::string last_error_;
};

}  // namespace tt::canopen
