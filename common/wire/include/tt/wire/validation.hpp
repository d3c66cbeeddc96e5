// Message validation rules, shared by the consumer and the fuzz target.
// A rule verdict either drops one message (counted) or closes the connection.
#pragma once

#include <array>
#include <cstdint>

#include "tt/core/time.hpp"
#include "tt/wire/observation.hpp"

namespace tt::v1 {
class Envelope;
}

namespace tt::wire {

struct ValidationLimits {
  std::array<double, 3> position_min_m{-3.0, -2.5, -0.8};  ///< world box around the table
  std::array<double, 3> position_max_m{3.0, 2.5, 3.0};
  double max_image_coordinate_px = 20000.0;  ///< |u|, |v| bound
  double max_sigma_m = 10.0;
  Nanos max_future = 50 * kNanosPerMilli;  ///< capture time after "now" (motion clock)
};

enum class Verdict : std::uint8_t {
  kAccept,
  // Dropped, connection kept:
  kNonFinite,       ///< NaN or Inf anywhere
  kOutOfRange,      ///< position outside the limits box, or bad centre / sigma
  kFromFuture,      ///< capture time too far after now
  kBackwards,       ///< capture time or sequence not increasing
  kTooManyCentres,  ///< more than kMaxCameras image centres
  // Connection closed:
  kBeforeHello,    ///< data before a valid Hello
  kUnparseable,    ///< payload is not an Envelope
  kEmptyEnvelope,  ///< no payload member set
  kUnexpected,     ///< a message this role must not send (e.g. second Hello)
};
inline constexpr std::size_t kVerdictCount = 10;

const char* toString(Verdict verdict) noexcept;
/// True for verdicts after which the connection must be closed.
constexpr bool closesConnection(Verdict v) noexcept {
  return v >= Verdict::kBeforeHello;
}

/// Content rules of one observation whose capture time is already in the
/// motion clock. `last` is the previous accepted one (nullptr for the first).
Verdict checkObservation(const Observation& obs, const Observation* last, Nanos now,
                         const ValidationLimits& limits) noexcept;

/// Protocol rules a consumer applies to each Envelope of one connection.
class ConsumerProtocol {
 public:
  enum class Phase : std::uint8_t { kAwaitHello, kHelloReceived };

  /// Classifies an incoming message type against the phase; kAccept means
  /// "handle it". A Hello moves to kHelloReceived (version/role are checked by
  /// checkHello).
  Verdict onMessage(const tt::v1::Envelope& envelope) noexcept;
  /// The same by message type (tt::v1::Envelope::PayloadCase as int).
  Verdict onMessageKind(int payload_case) noexcept;
  [[nodiscard]] Phase phase() const noexcept { return phase_; }

 private:
  Phase phase_ = Phase::kAwaitHello;
};

enum class HelloCheck : std::uint8_t { kOk, kVersionMismatch, kWrongRole, kBadName };
const char* toString(HelloCheck check) noexcept;
/// `expected_role` is the role the peer must have (1 producer, 2 consumer).
HelloCheck checkHello(std::uint32_t schema_version, int role, std::size_t name_length,
                      int expected_role) noexcept;

}  // namespace tt::wire
