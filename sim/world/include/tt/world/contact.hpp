// The racket-ball contact model, evaluated offline from logs: the true ball
// (re-simulated from its launch state with common/ball's physics) against the
// racket poses the arm actually reached (from the logged drive feedback).
//
// The face is a disc of radius R around the racket frame origin, normal z_R,
// usable on both sides. Between two logged racket poses the pose is
// interpolated (position linearly, rotation by slerp); contact is the first
// time the ball centre comes within one ball radius of the face plane from
// the side it was on, located by bisection to 1e-9 s, and it is a hit when the
// ball centre is then within R of the face centre (in the plane). The ball
// leaves with common/ball's racket rebound, using the face's velocity at the
// contact point (linear and angular, from the neighbouring poses).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "tt/ball/racket_model.hpp"
#include "tt/ball/trajectory.hpp"

namespace tt::world {

using Vec3 = tt::ball::Vec3;

/// One racket pose on the world clock (s): R's origin is the face centre,
/// its z axis the face normal.
struct RacketSample {
  double t = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

struct ContactSettings {
  double racket_radius = 0.075;  ///< m
  tt::ball::RacketParams racket{};
};

struct Contact {
  double t = 0.0;                     ///< contact time (world clock, s)
  Vec3 ball_position = Vec3::Zero();  ///< ball centre at contact
  Vec3 racket_centre = Vec3::Zero();  ///< face centre at contact
  Vec3 normal = Vec3::Zero();         ///< face normal, pointing toward the ball
  Vec3 face_velocity = Vec3::Zero();  ///< velocity of the face at the contact point
  /// Distance of the ball centre from the face centre within the face plane:
  /// how far from the sweet spot the ball met the face (the intercept error).
  double offset = 0.0;
  bool on_face = false;          ///< offset <= racket radius: a hit
  tt::ball::BallState ball_in;   ///< ball just before contact
  tt::ball::BallState ball_out;  ///< ball just after (equal to ball_in if not on the face)
};

struct ContactResult {
  /// The first crossing of the face plane that is on the face, if any.
  std::optional<Contact> hit;
  /// The first crossing of the face plane beside the face, if no hit came first.
  std::optional<Contact> near_miss;
  /// Closest distance between ball centre and face centre over the track (m).
  double closest_approach = 0.0;
  double closest_approach_t = 0.0;
};

/// The racket pose interpolated at time t (t inside the track's span).
Eigen::Isometry3d interpolatePose(const RacketSample& a, const RacketSample& b, double t) noexcept;

/// Evaluates the contact of the ball flying from `launch` with the racket
/// track (sorted by time). Only the part of the track after launch.t counts.
ContactResult findContact(const tt::ball::BallModel& model, const tt::ball::BallState& launch,
                          const std::vector<RacketSample>& track, const ContactSettings& settings);

/// Advances a ball to time t through table bounces; false if the flight ends
/// (net, floor) first (then `s` is where it ended).
bool advanceBall(const tt::ball::BallModel& model, tt::ball::BallState& s, double t) noexcept;

}  // namespace tt::world
