// The contact model against closed-form cases: straight flights (no gravity,
// no drag) and a free fall, stationary, moving and tilted faces, a pass that
// falls between two logged poses, and a miss beside the face.
#include "tt/world/contact.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using tt::ball::BallModel;
using tt::ball::BallState;
using tt::world::ContactSettings;
using tt::world::findContact;
using tt::world::RacketSample;
using tt::world::Vec3;

constexpr double kR = 0.02;  // ball radius of the default table geometry

BallModel straightLineModel() {
  BallModel m;
  m.flight.gravity = 0.0;
  m.flight.drag_kd = 0.0;
  m.flight.magnus_km = 0.0;
  return m;
}

// A face whose normal (z_R) is `normal`, centre moving as c0 + v t, sampled every dt.
std::vector<RacketSample> linearTrack(const Vec3& c0, const Vec3& v, const Vec3& normal,
                                      double t_end, double dt) {
  const Eigen::Quaterniond q =
      Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), normal.normalized());
  std::vector<RacketSample> track;
  for (int k = 0; k * dt <= t_end + 1e-12; ++k) {
    RacketSample s;
    s.t = k * dt;
    s.pose.linear() = q.toRotationMatrix();
    s.pose.translation() = c0 + v * s.t;
    track.push_back(s);
  }
  return track;
}

BallState ballAt(const Vec3& p, const Vec3& v) {
  BallState b;
  b.position = p;
  b.velocity = v;
  return b;
}

// Restitution along the normal in the face's frame: (v_out - u).n = -e (v_in - u).n.
void expectNormalRestitution(const tt::world::Contact& c, double e) {
  const double in = (c.ball_in.velocity - c.face_velocity).dot(c.normal);
  const double out = (c.ball_out.velocity - c.face_velocity).dot(c.normal);
  EXPECT_LT(in, 0.0);
  EXPECT_NEAR(out, -e * in, 1e-9);
}

}  // namespace

TEST(Contact, StationaryFaceHeadOn) {
  const BallModel model = straightLineModel();
  const auto track = linearTrack({1.0, 0.03, 0.3}, Vec3::Zero(), -Vec3::UnitX(), 0.5, 0.003);
  ContactSettings settings;
  const auto result = findContact(model, ballAt({0.0, 0.0, 0.3}, {5.0, 0.0, 0.0}), track, settings);
  ASSERT_TRUE(result.hit);
  const auto& c = *result.hit;
  EXPECT_NEAR(c.t, (1.0 - kR) / 5.0, 1e-8);
  EXPECT_NEAR(c.ball_position.x(), 1.0 - kR, 1e-7);
  EXPECT_NEAR(c.offset, 0.03, 1e-9);
  EXPECT_TRUE(c.on_face);
  EXPECT_TRUE(c.normal.isApprox(-Vec3::UnitX(), 1e-12));
  EXPECT_LT(c.face_velocity.norm(), 1e-12);
  // No slip at a head-on contact without spin: only the normal velocity changes.
  EXPECT_NEAR(c.ball_out.velocity.x(), -settings.racket.impact.restitution * 5.0, 1e-9);
  EXPECT_NEAR(c.ball_out.velocity.y(), 0.0, 1e-9);
  EXPECT_NEAR(c.ball_out.velocity.z(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.ball_out.t, c.t);
}

TEST(Contact, FaceMovingIntoTheBall) {
  const BallModel model = straightLineModel();
  // x_ball = 5 t, x_face = 1.2 - 2 t; contact when x_face - x_ball = r.
  const auto track = linearTrack({1.2, 0.0, 0.3}, {-2.0, 0.0, 0.0}, -Vec3::UnitX(), 0.4, 0.003);
  const auto result = findContact(model, ballAt({0.0, 0.0, 0.3}, {5.0, 0.0, 0.0}), track, {});
  ASSERT_TRUE(result.hit);
  EXPECT_NEAR(result.hit->t, (1.2 - kR) / 7.0, 1e-8);
  EXPECT_TRUE(result.hit->face_velocity.isApprox(Vec3(-2.0, 0.0, 0.0), 1e-9));
  // Relative speed 7 m/s comes back as 0.78 * 7, plus the face's own 2 m/s.
  EXPECT_NEAR(result.hit->ball_out.velocity.x(), -0.78 * 7.0 - 2.0, 1e-9);
  expectNormalRestitution(*result.hit, 0.78);
}

TEST(Contact, PassBetweenTwoLoggedPosesIsFound) {
  const BallModel model = straightLineModel();
  // 20 ms between poses at 13 m/s closing speed: 0.26 m per interval, far more
  // than the 0.04 m band around the face.
  const auto track = linearTrack({1.5, 0.0, 0.3}, {-5.0, 0.0, 0.0}, -Vec3::UnitX(), 0.4, 0.02);
  const auto result = findContact(model, ballAt({0.0, 0.0, 0.3}, {8.0, 0.0, 0.0}), track, {});
  ASSERT_TRUE(result.hit);
  EXPECT_NEAR(result.hit->t, (1.5 - kR) / 13.0, 1e-8);
}

TEST(Contact, TiltedFaceContactPointAndOffset) {
  const BallModel model = straightLineModel();
  const double a = M_PI / 4.0;
  const Vec3 normal(-std::cos(a), std::sin(a), 0.0);
  const auto track = linearTrack({1.0, 0.0, 0.3}, Vec3::Zero(), normal, 0.5, 0.003);
  const auto result = findContact(model, ballAt({0.0, 0.0, 0.3}, {5.0, 0.0, 0.0}), track, {});
  ASSERT_TRUE(result.hit);
  // n.(b - c) = r with b - c = (x - 1, 0, 0): x = 1 - r / cos a; in-plane offset r tan a.
  const double x = 1.0 - kR / std::cos(a);
  EXPECT_NEAR(result.hit->t, x / 5.0, 1e-8);
  EXPECT_NEAR(result.hit->offset, kR * std::tan(a), 1e-8);
  expectNormalRestitution(*result.hit, 0.78);
  // The oblique impact turns the ball toward +y (along the normal's y).
  EXPECT_GT(result.hit->ball_out.velocity.y(), 0.0);
}

TEST(Contact, FreeFallOntoAnUpwardFace) {
  BallModel model;
  model.flight.drag_kd = 0.0;
  model.flight.magnus_km = 0.0;
  // Beside the table (|y| > width / 2) so only the racket is under the ball.
  const auto track = linearTrack({0.0, 1.0, 0.3}, Vec3::Zero(), Vec3::UnitZ(), 0.5, 0.003);
  const auto result = findContact(model, ballAt({0.0, 1.0, 0.5}, Vec3::Zero()), track, {});
  ASSERT_TRUE(result.hit);
  // 0.5 - g t^2 / 2 - 0.3 = r (RK4 is exact for constant acceleration).
  EXPECT_NEAR(result.hit->t, std::sqrt(2.0 * (0.2 - kR) / model.flight.gravity), 1e-8);
  EXPECT_NEAR(result.hit->offset, 0.0, 1e-12);
  expectNormalRestitution(*result.hit, 0.78);
}

TEST(Contact, BallBesideTheFaceIsANearMiss) {
  const BallModel model = straightLineModel();
  const auto track = linearTrack({1.0, 0.10, 0.3}, Vec3::Zero(), -Vec3::UnitX(), 0.5, 0.003);
  const auto result = findContact(model, ballAt({0.0, 0.0, 0.3}, {5.0, 0.0, 0.0}), track, {});
  EXPECT_FALSE(result.hit);
  ASSERT_TRUE(result.near_miss);
  EXPECT_NEAR(result.near_miss->offset, 0.10, 1e-9);
  EXPECT_FALSE(result.near_miss->on_face);
  EXPECT_TRUE(result.near_miss->ball_out.velocity.isApprox(result.near_miss->ball_in.velocity));
  // Closest approach over the logged samples: at least the lateral 0.10 m,
  // and within one sample's travel (5 m/s * 3 ms) of it.
  EXPECT_GE(result.closest_approach, 0.10 - 1e-12);
  EXPECT_LE(result.closest_approach, std::hypot(0.10, 0.015));
}

TEST(Contact, OnlyTheTrackAfterLaunchCountsAndShortTracksGiveNothing) {
  const BallModel model = straightLineModel();
  // The face sits in the ball's path only before launch (t < 1), then moves away.
  auto track = linearTrack({0.5, 0.0, 0.3}, Vec3::Zero(), -Vec3::UnitX(), 0.99, 0.003);
  auto later = linearTrack({0.5, 0.5, 0.3}, Vec3::Zero(), -Vec3::UnitX(), 1.0, 0.003);
  for (auto& s : later) {
    s.t += 1.0;
    track.push_back(s);
  }
  BallState launch = ballAt({0.0, 0.0, 0.3}, {5.0, 0.0, 0.0});
  launch.t = 1.0;
  EXPECT_FALSE(findContact(model, launch, track, {}).hit);
  EXPECT_FALSE(findContact(model, launch, {}, {}).hit);
  EXPECT_FALSE(findContact(model, launch, {track.front()}, {}).hit);
}

TEST(Contact, RotatingFaceAddsTheVelocityOfTheContactPoint) {
  const BallModel model = straightLineModel();
  // The face turns about world z at w = 10 rad/s around its centre, normal
  // -x at t = 0.196 s. The ball arrives 5 cm off the centre, where the turn
  // moves the face along x: w x (p - c) is the contact point's velocity.
  const double w = 10.0;
  const Eigen::Matrix3d facing_minus_x =
      Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), -Vec3::UnitX()).toRotationMatrix();
  std::vector<RacketSample> track;
  for (int k = 0; k <= 200; ++k) {
    RacketSample s;
    s.t = k * 0.001;
    s.pose.linear() =
        Eigen::AngleAxisd(w * (s.t - 0.196), Vec3::UnitZ()).toRotationMatrix() * facing_minus_x;
    s.pose.translation() = Vec3(1.0, 0.0, 0.3);
    track.push_back(s);
  }
  const auto result = findContact(model, ballAt({0.0, 0.05, 0.3}, {5.0, 0.0, 0.0}), track, {});
  ASSERT_TRUE(result.hit);
  const auto& c = *result.hit;
  const Vec3 contact_point = c.ball_position - kR * c.normal;
  const Vec3 expected = Vec3(0, 0, w).cross(contact_point - Vec3(1.0, 0.0, 0.3));
  EXPECT_NEAR((c.face_velocity - expected).norm(), 0.0, 1e-9);
  EXPECT_GT(expected.norm(), 0.4);  // the case is not trivial
  // The contact point lies on the face plane, 5 cm from the centre.
  EXPECT_NEAR(c.normal.dot(contact_point - c.racket_centre), 0.0, 1e-7);  // contact time to 1e-9 s
  EXPECT_NEAR(c.offset, (contact_point - c.racket_centre).norm(), 1e-9);
  EXPECT_NEAR(c.offset, 0.05, 2e-3);
  expectNormalRestitution(c, 0.78);
}
