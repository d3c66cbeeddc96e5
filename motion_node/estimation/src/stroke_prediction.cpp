#include "tt/estimation/stroke_prediction.hpp"

#include <cmath>

namespace tt::estimation {

std::string_view toString(PredictionStatus s) noexcept {
  switch (s) {
    case PredictionStatus::kOk:
      return "ok";
    case PredictionStatus::kNoTrack:
      return "no-track";
    case PredictionStatus::kNeverReaches:
      return "never-reaches";
    case PredictionStatus::kNet:
      return "net";
    case PredictionStatus::kOut:
      return "out";
    case PredictionStatus::kDoubleBounce:
      return "double-bounce";
    case PredictionStatus::kPassed:
      return "passed";
  }
  return "unknown";
}

namespace {

// Flies `s` to the next event while accumulating the transition matrix of the
// flow in chunks (re-linearising every few steps keeps this cheap).
ball::FlightEvent flyWithJacobian(const ball::BallModel& model, ball::BallState& s,
                                  const ball::FlyOptions& opt, Mat9& phi) noexcept {
  constexpr int kStepsPerChunk = 8;
  const double chunk = kStepsPerChunk * model.step_s;
  for (;;) {
    ball::FlyOptions o = opt;
    o.t_end = std::min(opt.t_end, s.t + chunk);
    const ball::BallState start = s;
    const ball::FlightEvent ev = ball::flyToNextEvent(model, s, o);
    const double dt = s.t - start.t;
    if (ev == ball::FlightEvent::kTableBounce) {
      // Linearise the flight up to the contact at the pre-bounce velocity.
      ball::BallState before = start;
      ball::FlyOptions to_contact;
      to_contact.t_end = s.t;
      to_contact.apply_bounce = false;
      to_contact.check_net = false;
      (void)ball::flyToNextEvent(model, before, to_contact);
      phi =
          flightTransition(model.flight, 0.5 * (start.velocity + before.velocity), start.spin, dt) *
          phi;
      phi = bounceSaltation(model, before, s) * phi;
      return ev;
    }
    if (dt > 0.0) {
      // Midpoint velocity: a second-order accurate linearisation over the chunk.
      phi = flightTransition(model.flight, 0.5 * (start.velocity + s.velocity), s.spin, dt) * phi;
    }
    if (ev != ball::FlightEvent::kTimeLimit || s.t >= opt.t_end) {
      return ev;
    }
  }
}

}  // namespace

StrokePrediction predictStroke(const ball::BallModel& model, const ball::BallState& state,
                               const Mat9& cov, const PredictionRequest& request) noexcept {
  StrokePrediction out;
  if (state.position.x() > request.plane_x) {
    out.status = PredictionStatus::kPassed;
    return out;
  }
  if (state.velocity.x() <= 0.0) {
    out.status = PredictionStatus::kNeverReaches;
    return out;
  }
  ball::BallState s = state;
  ball::FlyOptions opt;
  opt.t_end = state.t + request.horizon_s;
  opt.plane_x = request.plane_x;
  opt.check_net = state.position.x() < 0.0;
  Mat9 phi = Mat9::Identity();
  int robot_bounces = request.robot_bounces_seen;
  for (;;) {
    const ball::FlightEvent ev = flyWithJacobian(model, s, opt, phi);
    switch (ev) {
      case ball::FlightEvent::kTableBounce:
        if (s.position.x() > 0.0) {
          if (++robot_bounces > 1) {
            out.status = PredictionStatus::kDoubleBounce;
            return out;
          }
          out.bounce = s;
        }
        continue;
      case ball::FlightEvent::kNet:
        out.status = PredictionStatus::kNet;
        return out;
      case ball::FlightEvent::kFloor:
        out.status = PredictionStatus::kOut;
        return out;
      case ball::FlightEvent::kTimeLimit:
        out.status = PredictionStatus::kNeverReaches;
        return out;
      case ball::FlightEvent::kPlane:
        break;
    }
    if (s.velocity.x() <= 0.0) {
      out.status = PredictionStatus::kNeverReaches;
      return out;
    }
    out.at_plane = s;
    out.status = robot_bounces == 1 ? PredictionStatus::kOk : PredictionStatus::kOut;
    break;
  }
  // Crossing of the plane: dt = -dx / vx, so (y, z, t) = G phi dx0.
  const ball::Vec3& v = s.velocity;
  Eigen::Matrix<double, 3, kStateSize> g = Eigen::Matrix<double, 3, kStateSize>::Zero();
  g(0, 1) = 1.0;
  g(0, 0) = -v.y() / v.x();
  g(1, 2) = 1.0;
  g(1, 0) = -v.z() / v.x();
  g(2, 0) = -1.0 / v.x();
  const Eigen::Matrix<double, 3, kStateSize> j = g * phi;
  const Eigen::Matrix3d c = j * cov * j.transpose();
  out.sigma_y = std::sqrt(std::max(0.0, c(0, 0)));
  out.sigma_z = std::sqrt(std::max(0.0, c(1, 1)));
  out.sigma_t = std::sqrt(std::max(0.0, c(2, 2)));
  return out;
}

}  // namespace tt::estimation
