// IPv4 networks in CIDR notation, for the consumer's peer allowlist.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace tt::link {

struct Cidr {
  std::uint32_t network = 0;  ///< host byte order, already masked
  std::uint32_t mask = 0;
  int prefix_length = 0;

  /// "10.0.0.0/8", or a bare address meaning /32; nullopt if malformed.
  static std::optional<Cidr> parse(std::string_view text);
  [[nodiscard]] bool contains(std::uint32_t address_host_order) const noexcept {
    return (address_host_order & mask) == network;
  }
  [[nodiscard]] std::string toString() const;
};

/// Parses a dotted IPv4 address into host byte order.
std::optional<std::uint32_t> parseIpv4(std::string_view text);

}  // namespace tt::link
