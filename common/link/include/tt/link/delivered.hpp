// What the consumer hands to motion_node for each accepted observation.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "tt/core/time.hpp"
#include "tt/wire/observation.hpp"

namespace tt::link {

inline constexpr std::size_t kMaxNodeNameBytes = 64;

struct DeliveredObservation {
  /// capture_time already converted into the motion (consumer) clock.
  wire::Observation observation;
  Nanos sender_capture_time = 0;  ///< as sent, in the producer's clock
  Nanos receive_time = 0;         ///< consumer clock, when the frame was decoded
  Nanos clock_offset = 0;         ///< producer clock minus consumer clock used
  std::uint32_t producer_id = 0;  ///< connection number, unique per consumer run
  std::array<char, kMaxNodeNameBytes + 1> producer_name{};  ///< NUL-terminated

  [[nodiscard]] std::string_view producerName() const noexcept {
    return std::string_view(producer_name.data());
  }
};

}  // namespace tt::link
