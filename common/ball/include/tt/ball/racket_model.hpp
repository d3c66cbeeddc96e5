// Racket rebound: the impulse model of bounce_model.hpp on a moving racket
// face (restitution about 0.78, DESIGN.md section 5; friction of rubber).
#pragma once

#include "tt/ball/bounce_model.hpp"
#include "tt/ball/state.hpp"

namespace tt::ball {

struct RacketParams {
  ImpactParams impact{0.78, 0.35};
};

/// The ball's velocity and spin just after hitting a racket face with unit
/// normal `normal` (pointing toward the ball) and linear velocity
/// `racket_velocity` at the contact point.
void racketRebound(const RacketParams& p, double ball_radius, const Vec3& normal,
                   const Vec3& racket_velocity, Vec3& velocity, Vec3& spin) noexcept;

}  // namespace tt::ball
