#include "tt/ball/racket_model.hpp"

namespace tt::ball {

void racketRebound(const RacketParams& p, double ball_radius, const Vec3& normal,
                   const Vec3& racket_velocity, Vec3& velocity, Vec3& spin) noexcept {
  applyImpact(p.impact, ball_radius, normal, racket_velocity, velocity, spin);
}

}  // namespace tt::ball
