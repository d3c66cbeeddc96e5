#include "tt/world/return_flight.hpp"

namespace tt::world {

const char* toString(ReturnResult r) noexcept {
  switch (r) {
    case ReturnResult::kOpponentHalf:
      return "opponent_half";
    case ReturnResult::kOwnHalf:
      return "own_half";
    case ReturnResult::kNet:
      return "net";
    case ReturnResult::kOut:
      return "out";
    case ReturnResult::kLost:
      return "lost";
  }
  return "?";
}

ReturnFlight followReturn(const tt::ball::BallModel& model,
                          const tt::ball::BallState& after_contact, const Vec3& target,
                          double time_limit_s) noexcept {
  ReturnFlight out;
  tt::ball::BallState s = after_contact;
  tt::ball::FlyOptions opt;
  opt.t_end = after_contact.t + time_limit_s;
  opt.apply_bounce = false;  // stop at the landing point
  const auto event = tt::ball::flyToNextEvent(model, s, opt);
  out.landing = s;
  switch (event) {
    case tt::ball::FlightEvent::kTableBounce:
      out.result = s.position.x() < 0.0 ? ReturnResult::kOpponentHalf : ReturnResult::kOwnHalf;
      break;
    case tt::ball::FlightEvent::kNet:
      out.result = ReturnResult::kNet;
      break;
    case tt::ball::FlightEvent::kFloor:
      out.result = ReturnResult::kOut;
      break;
    default:
      out.result = ReturnResult::kLost;
      break;
  }
  if (out.result == ReturnResult::kOpponentHalf) {
    out.landing_error = (s.position.head<2>() - target.head<2>()).norm();
  }
  return out;
}

}  // namespace tt::world
