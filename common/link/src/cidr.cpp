#include "tt/link/cidr.hpp"

#include <charconv>

namespace tt::link {

std::optional<std::uint32_t> parseIpv4(std::string_view text) {
  std::uint32_t address = 0;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  for (int part = 0; part < 4; ++part) {
    if (part > 0) {
      if (p == end || *p != '.') return std::nullopt;
      ++p;
    }
    unsigned value = 0;
    const auto [next, ec] = std::from_chars(p, end, value);
    if (ec != std::errc() || next == p || next - p > 3 || value > 255) return std::nullopt;
    address = (address << 8) | value;
    p = next;
  }
  if (p != end) return std::nullopt;
  return address;
}

std::optional<Cidr> Cidr::parse(std::string_view text) {
  const auto slash = text.find('/');
  const auto address = parseIpv4(text.substr(0, slash));
  if (!address) return std::nullopt;
  int prefix = 32;
  if (slash != std::string_view::npos) {
    const auto digits = text.substr(slash + 1);
    const auto [next, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), prefix);
    if (ec != std::errc() || next != digits.data() + digits.size() || digits.empty() ||
        prefix < 0 || prefix > 32) {
      return std::nullopt;
    }
  }
  Cidr cidr;
  cidr.prefix_length = prefix;
  cidr.mask = prefix == 0 ? 0U : ~std::uint32_t{0} << (32 - prefix);
  cidr.network = *address & cidr.mask;
  return cidr;
}

std::string Cidr::toString() const {
  return std::to_string(network >> 24) + "." + std::to_string((network >> 16) & 0xFF) + "." +
         std::to_string((network >> 8) & 0xFF) + "." + std::to_string(network & 0xFF) + "/" +
         std::to_string(prefix_length);
}

}  // namespace tt::link
