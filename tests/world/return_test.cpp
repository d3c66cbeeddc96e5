// Return flights against closed-form projectile motion (gravity only).
#include <gtest/gtest.h>

#include <cmath>

#include "tt/world/return_flight.hpp"

namespace {

using tt::ball::BallModel;
using tt::ball::BallState;
using tt::world::followReturn;
using tt::world::ReturnResult;
using tt::world::Vec3;

BallModel gravityOnly() {
  BallModel m;
  m.flight.drag_kd = 0.0;
  m.flight.magnus_km = 0.0;
  return m;
}

BallState launch(const Vec3& p, const Vec3& v) {
  BallState b;
  b.position = p;
  b.velocity = v;
  return b;
}

}  // namespace

TEST(ReturnFlight, LandsOnTheOpponentsHalfWhereProjectileMotionSays) {
  const BallModel m = gravityOnly();
  const double g = m.flight.gravity;
  const double r = m.table.ball_radius;
  const Vec3 v(-5.0, 0.2, 1.0);
  const auto ret = followReturn(m, launch({1.25, 0.0, 0.3}, v), Vec3(-0.685, 0.0, 0.0), 3.0);
  ASSERT_EQ(ret.result, ReturnResult::kOpponentHalf);
  // 0.3 + vz t - g t^2 / 2 = r.
  const double t = (v.z() + std::sqrt(v.z() * v.z() + 2.0 * g * (0.3 - r))) / g;
  EXPECT_NEAR(ret.landing.t, t, 1e-8);
  EXPECT_NEAR(ret.landing.position.x(), 1.25 + v.x() * t, 1e-7);
  EXPECT_NEAR(ret.landing.position.y(), v.y() * t, 1e-7);
  EXPECT_NEAR(ret.landing_error, std::hypot(1.25 + v.x() * t + 0.685, v.y() * t), 1e-7);
}

TEST(ReturnFlight, ShortLowAndLongBallsAreNotReturns) {
  const BallModel m = gravityOnly();
  const Vec3 target(-0.685, 0.0, 0.0);
  // Flat and slow: drops onto the robot's own half before the net.
  EXPECT_EQ(followReturn(m, launch({1.25, 0.0, 0.17}, {-3.0, 0.0, 0.0}), target, 3.0).result,
            ReturnResult::kOwnHalf);
  // Reaches x = 0 at t = 0.156 s at z = 0.158 m, below the net top plus a radius.
  const auto net = followReturn(m, launch({1.25, 0.0, 0.2}, {-8.0, 0.0, 0.5}), target, 3.0);
  EXPECT_EQ(net.result, ReturnResult::kNet);
  EXPECT_NEAR(net.landing.position.x(), 0.0, 1e-9);
  // Far too long: over the end line to the floor.
  const auto out = followReturn(m, launch({1.25, 0.0, 0.3}, {-12.0, 0.0, 1.5}), target, 3.0);
  EXPECT_EQ(out.result, ReturnResult::kOut);
  EXPECT_NEAR(out.landing.position.z(), m.table.floor_z + m.table.ball_radius, 1e-9);
  EXPECT_EQ(out.landing_error, 0.0);
  // Straight up beside the table: still flying when the time limit ends.
  EXPECT_EQ(followReturn(m, launch({1.25, 1.5, 0.3}, {0.0, 0.0, 20.0}), target, 1.0).result,
            ReturnResult::kLost);
}
