#include "tt/world/contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tt::world {
namespace {

using tt::ball::BallState;

struct FaceState {
  Vec3 centre;
  Vec3 normal;
};

FaceState faceAt(const RacketSample& a, const RacketSample& b, double t) {
  const auto pose = interpolatePose(a, b, t);
  return {pose.translation(), pose.linear().col(2)};
}

// Ball state at time t starting from `from` (from.t <= t); nullopt if the
// flight ended before t.
std::optional<BallState> ballAt(const tt::ball::BallModel& model, const BallState& from, double t) {
  BallState s = from;
  if (!advanceBall(model, s, t)) {
    return std::nullopt;
  }
  return s;
}

}  // namespace

bool advanceBall(const tt::ball::BallModel& model, BallState& s, double t) noexcept {
  tt::ball::FlyOptions opt;
  opt.t_end = t;
  for (;;) {
    const auto event = tt::ball::flyToNextEvent(model, s, opt);
    if (event == tt::ball::FlightEvent::kTimeLimit) {
      return true;
    }
    if (event != tt::ball::FlightEvent::kTableBounce) {
      return false;  // net or floor: the flight is over
    }
  }
}

Eigen::Isometry3d interpolatePose(const RacketSample& a, const RacketSample& b, double t) noexcept {
  const double span = b.t - a.t;
  const double u = span > 0.0 ? std::clamp((t - a.t) / span, 0.0, 1.0) : 0.0;
  const Eigen::Quaterniond qa(a.pose.linear());
  const Eigen::Quaterniond qb(b.pose.linear());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = qa.slerp(u, qb).toRotationMatrix();
  pose.translation() = (1.0 - u) * a.pose.translation() + u * b.pose.translation();
  return pose;
}

ContactResult findContact(const tt::ball::BallModel& model, const BallState& launch,
                          const std::vector<RacketSample>& track, const ContactSettings& settings) {
  ContactResult result;
  result.closest_approach = std::numeric_limits<double>::infinity();
  const double r = model.table.ball_radius;

  // First interval that ends after launch.
  std::size_t k = 0;
  while (k + 1 < track.size() && track[k + 1].t <= launch.t) {
    ++k;
  }
  if (track.size() < 2 || track[k + 1].t <= launch.t) {
    return result;
  }
  BallState ball = launch;
  double t0 = std::max(launch.t, track[k].t);
  if (!advanceBall(model, ball, t0)) {
    return result;
  }

  for (; k + 1 < track.size(); ++k) {
    const RacketSample& a = track[k];
    const RacketSample& b = track[k + 1];
    const double t1 = b.t;
    if (!(t1 > t0)) {
      continue;  // duplicate timestamps
    }
    const auto ball1 = ballAt(model, ball, t1);
    if (!ball1) {
      break;  // the ball left play before reaching the rest of the track
    }
    const FaceState f0 = faceAt(a, b, t0);
    const FaceState f1 = faceAt(a, b, t1);
    for (const auto& [state, face] : {std::pair{ball, f0}, std::pair{*ball1, f1}}) {
      const double d = (state.position - face.centre).norm();
      if (d < result.closest_approach) {
        result.closest_approach = d;
        result.closest_approach_t = state.t;
      }
    }

    // Signed distance of the ball centre from the face plane, on each side.
    const double g0 = f0.normal.dot(ball.position - f0.centre);
    const double g1 = f1.normal.dot(ball1->position - f1.centre);
    const double side = g0 >= 0.0 ? 1.0 : -1.0;
    // Entered the contact band (|g| <= r) from the side it was on, or jumped
    // through the plane within one interval.
    const bool crossed = side * g0 > r && (side * g1 <= r);
    if (crossed) {
      // Bisection on h(t) = side * g(t) - r, positive at t0, <= 0 at t1.
      double lo = t0;
      double hi = t1;
      while (hi - lo > 1e-9) {
        const double mid = 0.5 * (lo + hi);
        const auto bm = ballAt(model, ball, mid);
        const FaceState fm = faceAt(a, b, mid);
        if (bm && side * fm.normal.dot(bm->position - fm.centre) - r > 0.0) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      Contact c;
      c.t = hi;
      c.ball_in = ballAt(model, ball, hi).value_or(*ball1);
      const FaceState fc = faceAt(a, b, hi);
      c.ball_position = c.ball_in.position;
      c.racket_centre = fc.centre;
      c.normal = side * fc.normal;
      const Vec3 rel = c.ball_position - fc.centre;
      c.offset = (rel - fc.normal.dot(rel) * fc.normal).norm();
      c.on_face = c.offset <= settings.racket_radius;

      // Face velocity at the contact point from the bracketing poses.
      const double dt = b.t - a.t;
      const Vec3 linear = (b.pose.translation() - a.pose.translation()) / dt;
      const Eigen::AngleAxisd turn(b.pose.linear() * a.pose.linear().transpose());  // world frame
      const Vec3 angular = turn.angle() * turn.axis() / dt;
      const Vec3 contact_point = c.ball_position - r * c.normal;
      c.face_velocity = linear + angular.cross(contact_point - fc.centre);

      c.ball_out = c.ball_in;
      if (c.on_face) {
        tt::ball::racketRebound(settings.racket, r, c.normal, c.face_velocity, c.ball_out.velocity,
                                c.ball_out.spin);
        result.hit = c;
        return result;
      }
      if (!result.near_miss) {
        result.near_miss = c;
      }
    }
    ball = *ball1;
    t0 = t1;
  }
  return result;
}

}  // namespace tt::world
