#include "tt/wire/validation.hpp"

#include <cmath>

#include "tt/v1/link.pb.h"

namespace tt::wire {

const char* toString(Verdict verdict) noexcept {
  switch (verdict) {
    case Verdict::kAccept:
      return "accepted";
    case Verdict::kNonFinite:
      return "non-finite value";
    case Verdict::kOutOfRange:
      return "value out of range";
    case Verdict::kFromFuture:
      return "capture time in the future";
    case Verdict::kBackwards:
      return "capture time or sequence going backwards";
    case Verdict::kTooManyCentres:
      return "too many image centres";
    case Verdict::kBeforeHello:
      return "data before hello";
    case Verdict::kUnparseable:
      return "unparseable payload";
    case Verdict::kEmptyEnvelope:
      return "empty envelope";
    case Verdict::kUnexpected:
      return "unexpected message";
  }
  return "?";
}

const char* toString(HelloCheck check) noexcept {
  switch (check) {
    case HelloCheck::kOk:
      return "ok";
    case HelloCheck::kVersionMismatch:
      return "schema version mismatch";
    case HelloCheck::kWrongRole:
      return "wrong role";
    case HelloCheck::kBadName:
      return "node name empty or too long";
  }
  return "?";
}

namespace {
bool finite(double v) noexcept {
  return std::isfinite(v);
}
}  // namespace

Verdict checkObservation(const Observation& obs, const Observation* last, Nanos now,
                         const ValidationLimits& limits) noexcept {
  if (obs.num_centres > kMaxCameras) return Verdict::kTooManyCentres;
  for (double p : obs.position_m) {
    if (!finite(p)) return Verdict::kNonFinite;
  }
  if (!finite(obs.position_sigma_m) || !finite(obs.reprojection_error_px)) {
    return Verdict::kNonFinite;
  }
  for (std::uint32_t i = 0; i < obs.num_centres; ++i) {
    if (!finite(obs.centres[i].u_px) || !finite(obs.centres[i].v_px)) return Verdict::kNonFinite;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    if (obs.position_m[k] < limits.position_min_m[k] ||
        obs.position_m[k] > limits.position_max_m[k]) {
      return Verdict::kOutOfRange;
    }
  }
  if (obs.position_sigma_m < 0.0 || obs.position_sigma_m > limits.max_sigma_m ||
      obs.reprojection_error_px < 0.0) {
    return Verdict::kOutOfRange;
  }
  for (std::uint32_t i = 0; i < obs.num_centres; ++i) {
    if (std::fabs(obs.centres[i].u_px) > limits.max_image_coordinate_px ||
        std::fabs(obs.centres[i].v_px) > limits.max_image_coordinate_px) {
      return Verdict::kOutOfRange;
    }
  }
  // Written as a subtraction against a bound so extreme values cannot overflow.
  if (obs.capture_time > now && obs.capture_time - now > limits.max_future) {
    return Verdict::kFromFuture;
  }
  if (last != nullptr &&
      (obs.capture_time < last->capture_time || obs.sequence <= last->sequence)) {
    return Verdict::kBackwards;
  }
  return Verdict::kAccept;
}

Verdict ConsumerProtocol::onMessage(const tt::v1::Envelope& envelope) noexcept {
  return onMessageKind(static_cast<int>(envelope.payload_case()));
}

Verdict ConsumerProtocol::onMessageKind(int payload_case) noexcept {
  using P = tt::v1::Envelope::PayloadCase;
  const auto kind = static_cast<P>(payload_case);
  if (kind == P::PAYLOAD_NOT_SET) return Verdict::kEmptyEnvelope;
  if (phase_ == Phase::kAwaitHello) {
    if (kind == P::kHello) {
      phase_ = Phase::kHelloReceived;
      return Verdict::kAccept;
    }
    // A producer may say why it leaves before its hello; anything else is early.
    return kind == P::kError ? Verdict::kAccept : Verdict::kBeforeHello;
  }
  switch (kind) {
    case P::kObservation:
    case P::kPing:
    case P::kPong:
    case P::kHeartbeat:
    case P::kError:
    case P::kStrikePlan:
      return Verdict::kAccept;
    case P::kHello:
    case P::PAYLOAD_NOT_SET:
      break;
  }
  return Verdict::kUnexpected;  // a second hello, or a member this build does not know
}

HelloCheck checkHello(std::uint32_t schema_version, int role, std::size_t name_length,
                      int expected_role) noexcept {
  if (schema_version != static_cast<std::uint32_t>(tt::v1::SCHEMA_VERSION_CURRENT)) {
    return HelloCheck::kVersionMismatch;
  }
  if (role != expected_role) return HelloCheck::kWrongRole;
  if (name_length == 0 || name_length > 64) return HelloCheck::kBadName;
  return HelloCheck::kOk;
}

}  // namespace tt::wire
