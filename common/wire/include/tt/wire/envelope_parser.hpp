// Parses frames into kept messages. A frame that is exactly one observation
// (what producers send, many per second) is parsed into a kept
// BallObservation, whose storage protobuf reuses: no allocation in steady
// state. Other frames (hello, pings, heartbeats: a few per second) are parsed
// into a kept Envelope, which may allocate when the message type changes.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "tt/v1/link.pb.h"

namespace tt::wire {

class EnvelopeParser {
 public:
  EnvelopeParser();

  /// False if the payload is not a valid Envelope. Then kind() tells which
  /// member is set (PAYLOAD_NOT_SET for an empty Envelope).
  bool parse(std::span<const std::uint8_t> payload) noexcept;

  [[nodiscard]] tt::v1::Envelope::PayloadCase kind() const noexcept { return kind_; }
  /// Valid after parse() returned true with kind() == kObservation.
  [[nodiscard]] const tt::v1::BallObservation& observation() const noexcept;
  /// Valid after parse() returned true with any other kind().
  [[nodiscard]] const tt::v1::Envelope& envelope() const noexcept { return envelope_; }

 private:
  tt::v1::Envelope envelope_;
  tt::v1::BallObservation observation_;
  bool fast_ = false;
  tt::v1::Envelope::PayloadCase kind_ = tt::v1::Envelope::PAYLOAD_NOT_SET;
};

}  // namespace tt::wire
