// Heartbeat consumer (CiA 301): remembers each expected node's NMT state and
// when its last heartbeat came, and names the first node whose heartbeat is
// overdue. Fixed arrays indexed by node id: no allocation, safe in the cycle.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "tt/can/frame.hpp"
#include "tt/canopen/nmt.hpp"
#include "tt/core/time.hpp"

namespace tt::canopen {

class HeartbeatConsumer {
 public:
  /// Starts watching `node`: a heartbeat must come within `timeout` of `now`
  /// and of every heartbeat after it.
  void expect(std::uint8_t node, Nanos timeout, Nanos now) noexcept {
    if (node == 0 || node > kMaxNodeId) return;
    Entry& e = nodes_[node];
    e.expected = true;
    e.timeout = timeout;
    e.last = now;
  }
  /// Feeds one heartbeat frame (0x700+id); ignores other frames. Returns the
  /// state it carried.
  std::optional<NmtState> onFrame(const can::Frame& f) noexcept {
    const Classified c = classify(f);
    if (c.service != Service::heartbeat) return std::nullopt;
    const auto state = parseHeartbeat(f);
    if (!state) return std::nullopt;
    Entry& e = nodes_[c.node];
    e.seen = true;
    e.state = *state;
    e.last = f.timestamp;
    return state;
  }
  /// The lowest expected node whose heartbeat is overdue at `now`.
  [[nodiscard]] std::optional<std::uint8_t> firstTimedOut(Nanos now) const noexcept {
    for (std::size_t n = 1; n <= kMaxNodeId; ++n) {
      const Entry& e = nodes_[n];
      if (e.expected && now - e.last > e.timeout) return static_cast<std::uint8_t>(n);
    }
    return std::nullopt;
  }
  [[nodiscard]] bool seen(std::uint8_t node) const noexcept { return nodes_[node & 0x7F].seen; }
  [[nodiscard]] NmtState state(std::uint8_t node) const noexcept {
    return nodes_[node & 0x7F].state;
  }
  [[nodiscard]] Nanos lastSeen(std::uint8_t node) const noexcept {
    return nodes_[node & 0x7F].last;
  }

 private:
  struct Entry {
    bool expected = false;
    bool seen = false;
    NmtState state = NmtState::boot_up;
    Nanos timeout = 0;
    Nanos last = 0;
  };
  std::array<Entry, kMaxNodeId + 1> nodes_{};
};

}  // namespace tt::canopen
