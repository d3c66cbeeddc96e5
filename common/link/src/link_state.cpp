#include "tt/link/link_state.hpp"

#include "tt/link/producer.hpp"

namespace tt::link {

const char* toString(LinkState state) noexcept {
  switch (state) {
    case LinkState::kStopped:
      return "stopped";
    case LinkState::kConnecting:
      return "connecting";
    case LinkState::kHandshake:
      return "handshake";
    case LinkState::kReady:
      return "ready";
    case LinkState::kBackoff:
      return "backoff";
    case LinkState::kListening:
      return "listening";
  }
  return "?";
}

const char* toString(PublishResult result) noexcept {
  switch (result) {
    case PublishResult::kQueued:
      return "queued";
    case PublishResult::kNotReady:
      return "not ready";
    case PublishResult::kBufferFull:
      return "send buffer full";
    case PublishResult::kEncodeFailed:
      return "encode failed";
  }
  return "?";
}

}  // namespace tt::link
