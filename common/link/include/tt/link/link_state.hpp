// Connection states reported by both ends of the link.
#pragma once

#include <cstdint>

namespace tt::link {

enum class LinkState : std::uint8_t {
  kStopped,     ///< not started, or stopped
  kConnecting,  ///< producer: TCP connect in progress
  kHandshake,   ///< hello sent, waiting for the peer's hello (and first clock sync)
  kReady,       ///< observations flow
  kBackoff,     ///< producer: waiting before the next connection attempt
  kListening,   ///< consumer: accepting, no producer connected
};

const char* toString(LinkState state) noexcept;

}  // namespace tt::link
