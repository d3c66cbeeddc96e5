// Flight, bounce, event location and serve generation of tt_ball against
// closed forms and physical invariants.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tt/ball/config.hpp"
#include "tt/ball/racket_model.hpp"
#include "tt/ball/serve.hpp"
#include "tt/ball/trajectory.hpp"
#include "tt/core/config.hpp"

namespace tb = tt::ball;
using tb::Vec3;

namespace {

tb::BallModel dragFree() {
  tb::BallModel m;
  m.flight.drag_kd = 0.0;
  m.flight.magnus_km = 0.0;
  return m;
}

tb::BallState state(Vec3 p, Vec3 v, Vec3 w = Vec3::Zero()) {
  tb::BallState s;
  s.position = p;
  s.velocity = v;
  s.spin = w;
  return s;
}

// Reflection y -> -y: positions and velocities flip y; spin (a pseudo-vector)
// flips x and z.
tb::BallState mirror(const tb::BallState& s) {
  tb::BallState m = s;
  m.position.y() = -s.position.y();
  m.velocity.y() = -s.velocity.y();
  m.spin.x() = -s.spin.x();
  m.spin.z() = -s.spin.z();
  return m;
}

}  // namespace

TEST(BallFlight, DragFreeFlightMatchesClosedForm) {
  const tb::BallModel m = dragFree();
  const Vec3 p0(-1.2, 0.1, 0.3);
  const Vec3 v0(5.0, 0.4, 1.5);
  tb::BallState s = state(p0, v0);
  tb::FlyOptions opt;
  opt.t_end = 0.2;  // before the table contact
  ASSERT_EQ(tb::flyToNextEvent(m, s, opt), tb::FlightEvent::kTimeLimit);
  const double t = 0.2;
  const Vec3 g(0, 0, -m.flight.gravity);
  EXPECT_LT((s.position - (p0 + v0 * t + 0.5 * g * t * t)).norm(), 1e-12);
  EXPECT_LT((s.velocity - (v0 + g * t)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(s.t, t);
}

TEST(BallFlight, VerticalFallWithDragMatchesTanhClosedForm) {
  // Ball released at rest: v(t) = -vt tanh(g t / vt), vt = sqrt(g / k_d),
  // z(t) = z0 - vt^2 / g ln cosh(g t / vt).
  tb::BallModel m;
  m.flight.magnus_km = 0.0;
  m.step_s = 0.001;
  tb::BallState s = state(Vec3(3.0, 0.0, 2.0), Vec3::Zero());  // off the table: falls to floor
  tb::FlyOptions opt;
  opt.t_end = 0.5;
  ASSERT_EQ(tb::flyToNextEvent(m, s, opt), tb::FlightEvent::kTimeLimit);
  const double g = m.flight.gravity;
  const double vt = std::sqrt(g / m.flight.drag_kd);
  const double t = 0.5;
  EXPECT_NEAR(s.velocity.z(), -vt * std::tanh(g * t / vt), 1e-10);
  EXPECT_NEAR(s.position.z(), 2.0 - vt * vt / g * std::log(std::cosh(g * t / vt)), 1e-10);
}

TEST(BallFlight, DragJacobianMatchesFiniteDifferences) {
  tb::FlightParams p;
  p.magnus_km = 0.002;
  const Vec3 v(4.0, -1.0, 2.0);
  const Vec3 w(10.0, 120.0, -30.0);
  const Eigen::Matrix3d j = tb::flightAccelerationJacobian(p, v, w);
  for (int k = 0; k < 3; ++k) {
    Vec3 dv = Vec3::Zero();
    dv[k] = 1e-6;
    const Vec3 fd =
        (tb::flightAcceleration(p, v + dv, w) - tb::flightAcceleration(p, v - dv, w)) / 2e-6;
    EXPECT_LT((j.col(k) - fd).norm(), 1e-7) << "column " << k;
  }
}

TEST(BallFlight, MagnusForceOfTopspinPointsDown) {
  tb::FlightParams p;
  p.drag_kd = 0.0;
  p.magnus_km = 0.001;
  // Topspin of a ball moving +x: axis z x x = +y.
  const Vec3 a = tb::flightAcceleration(p, Vec3(6, 0, 0), Vec3(0, 150, 0));
  EXPECT_NEAR(a.z(), -p.gravity - 0.001 * 150 * 6, 1e-12);
  EXPECT_NEAR(a.x(), 0.0, 1e-12);
}

TEST(BallEvents, BounceTimeIsFoundToOneMicrosecond) {
  const tb::BallModel m = dragFree();
  const double z0 = 0.3;
  const double vz = 0.5;
  const double g = m.flight.gravity;
  const double r = m.table.ball_radius;
  // z0 + vz t - g t^2 / 2 = r
  const double t_contact = (vz + std::sqrt(vz * vz + 2.0 * g * (z0 - r))) / g;
  for (double step : {0.002, 0.005, 0.01}) {
    tb::BallModel mm = m;
    mm.step_s = step;
    tb::BallState s = state(Vec3(-0.5, 0.0, z0), Vec3(3.0, 0.0, vz));
    ASSERT_EQ(tb::flyToNextEvent(mm, s, {}), tb::FlightEvent::kTableBounce);
    EXPECT_NEAR(s.t, t_contact, 1e-6) << "step " << step;
    EXPECT_NEAR(s.t, t_contact, 1e-9) << "step " << step;
    EXPECT_DOUBLE_EQ(s.position.z(), r);
    EXPECT_GT(s.velocity.z(), 0.0);
  }
}

TEST(BallEvents, BounceTimeWithDragAgreesAcrossSteps) {
  // No closed form with drag: a coarse step must agree with a 1e-5 s step.
  tb::BallModel fine;
  fine.step_s = 1e-5;
  tb::BallModel coarse;
  coarse.step_s = 0.004;
  tb::BallState a = state(Vec3(-1.4, 0.2, 0.25), Vec3(6.0, 0.3, 1.0), Vec3(0, 80, 0));
  tb::BallState b = a;
  ASSERT_EQ(tb::flyToNextEvent(fine, a, {}), tb::FlightEvent::kTableBounce);
  ASSERT_EQ(tb::flyToNextEvent(coarse, b, {}), tb::FlightEvent::kTableBounce);
  EXPECT_NEAR(a.t, b.t, 1e-6);
  EXPECT_LT((a.position - b.position).norm(), 1e-5);
}

TEST(BallEvents, NetIsDetectedAndCleared) {
  tb::BallModel m;
  tb::BallState low = state(Vec3(-0.3, 0.0, 0.1), Vec3(5.0, 0.0, 0.0));
  EXPECT_EQ(tb::flyToNextEvent(m, low, {}), tb::FlightEvent::kNet);
  EXPECT_NEAR(low.position.x(), 0.0, 1e-9);
  tb::BallState high = state(Vec3(-1.0, 0.0, 0.45), Vec3(5.0, 0.0, 0.0));
  EXPECT_EQ(tb::flyToNextEvent(m, high, {}), tb::FlightEvent::kTableBounce);
  EXPECT_GT(high.position.x(), 0.0);
}

TEST(BallEvents, PlaneCrossingIsExact) {
  tb::BallModel m;
  tb::BallState s = state(Vec3(0.2, 0.0, 0.3), Vec3(4.0, 0.5, 0.5));
  tb::FlyOptions opt;
  opt.plane_x = 1.25;
  ASSERT_EQ(tb::flyToNextEvent(m, s, opt), tb::FlightEvent::kPlane);
  EXPECT_NEAR(s.position.x(), 1.25, 1e-12);
}

TEST(BallEvents, BallMissingTheTableReachesTheFloor) {
  tb::BallModel m;
  tb::BallState s = state(Vec3(1.0, 0.0, 0.3), Vec3(4.0, 0.0, 0.0));
  EXPECT_EQ(tb::flyToNextEvent(m, s, {}), tb::FlightEvent::kFloor);
  EXPECT_NEAR(s.position.z(), m.table.floor_z + m.table.ball_radius, 1e-9);
}

TEST(BallEvents, MirroredProblemsGiveMirroredTrajectories) {
  tb::BallModel m;
  m.bounce.kind = tb::BounceKind::kSpin;
  m.bounce.linear.k = Vec3(0.7, 0.7, -0.9);  // symmetric in y for the linear model too
  const tb::BallState a0 = state(Vec3(-1.3, 0.3, 0.3), Vec3(5.5, -0.8, 0.8), Vec3(20, 90, 25));
  const auto ta = tb::sampleTrajectory(m, a0, 125.0, 0.6);
  const auto tm = tb::sampleTrajectory(m, mirror(a0), 125.0, 0.6);
  ASSERT_EQ(ta.samples.size(), tm.samples.size());
  ASSERT_EQ(ta.bounces.size(), 1U);
  for (std::size_t i = 0; i < ta.samples.size(); ++i) {
    const auto ma = mirror(ta.samples[i].state);
    EXPECT_LT((ma.position - tm.samples[i].state.position).norm(), 1e-12);
    EXPECT_LT((ma.spin - tm.samples[i].state.spin).norm(), 1e-9);
  }
}

TEST(BallBounce, LinearModelIsThePapersFormula) {
  tb::TableBounceModel b;
  b.linear.k = Vec3(0.50259, 0.75204, -0.87613);
  b.linear.b = Vec3(0.50652, -0.011442, 0.32194);
  tb::BallState s = state(Vec3(0.5, 0, 0.02), Vec3(4.0, 1.0, -3.0));
  b.apply(s, 0.02);
  EXPECT_NEAR(s.velocity.x(), 0.50259 * 4.0 + 0.50652, 1e-12);
  EXPECT_NEAR(s.velocity.y(), 0.75204 * 1.0 - 0.011442, 1e-12);
  EXPECT_NEAR(s.velocity.z(), -0.87613 * -3.0 + 0.32194, 1e-12);
}

TEST(BallBounce, LinearSpinGainGivesTheSpinOfTheImpulseModel) {
  // With spin_gain 1 the linear model spins the ball as the friction impulse
  // that makes its tangential change would: compared with applyImpact (an
  // independent computation of impulse and spin) on the same velocity change.
  const double r = 0.02;
  const tb::ImpactParams p{0.88, 0.25};
  for (const Vec3& w0 : {Vec3(0, 0, 0), Vec3(0, -300, 20), Vec3(50, 120, -40)}) {
    const Vec3 v0(3.4, 0.3, -3.1);
    Vec3 v1 = v0;
    Vec3 w1 = w0;
    tb::applyImpact(p, r, Vec3::UnitZ(), Vec3::Zero(), v1, w1);
    tb::TableBounceModel b;
    b.linear.k = v1.cwiseQuotient(v0);
    b.linear.b.setZero();
    b.linear.spin_gain = 1.0;
    tb::BallState s = state(Vec3(0.5, 0, r), v0);
    s.spin = w0;
    b.apply(s, r);
    EXPECT_LT((s.velocity - v1).norm(), 1e-12);
    EXPECT_LT((s.spin - w1).norm(), 1e-9) << "w0 " << w0.transpose();
    // The paper's model (gain 0) keeps the spin.
    b.linear.spin_gain = 0.0;
    tb::BallState t = state(Vec3(0.5, 0, r), v0);
    t.spin = w0;
    b.apply(t, r);
    EXPECT_EQ(t.spin, w0);
  }
  // A ball skidding forward leaves with topspin (w_y > 0 for +x motion).
  tb::TableBounceModel b;
  b.linear.spin_gain = 1.0;
  tb::BallState s = state(Vec3(0.5, 0, r), Vec3(4.0, 0.0, -3.0));
  b.apply(s, r);
  EXPECT_NEAR(s.spin.y(), 1.5 / r * (1.0 - 0.68) * 4.0, 1e-9);
}

TEST(BallBounce, SpinImpactConservesAngularMomentumAboutContactAndLosesEnergy) {
  // For an impulse through the contact point, angular momentum about that
  // point is conserved: m r_c x v + I w, with r_c the centre relative to it.
  const double r = 0.02;
  const double mass = 0.0027;
  const double inertia = 2.0 / 3.0 * mass * r * r;
  tb::ImpactParams p{0.9, 0.25};
  for (const Vec3& w0 : {Vec3(0, 0, 0), Vec3(0, 150, 0), Vec3(0, -200, 40), Vec3(0, 600, 0)}) {
    Vec3 v(5.0, 0.5, -3.0);
    Vec3 w = w0;
    const Vec3 centre = r * Vec3::UnitZ();
    const Vec3 l0 = mass * centre.cross(v) + inertia * w;
    const double e0 = 0.5 * mass * v.squaredNorm() + 0.5 * inertia * w.squaredNorm();
    tb::applyImpact(p, r, Vec3::UnitZ(), Vec3::Zero(), v, w);
    const Vec3 l1 = mass * centre.cross(v) + inertia * w;
    const double e1 = 0.5 * mass * v.squaredNorm() + 0.5 * inertia * w.squaredNorm();
    EXPECT_LT((l0 - l1).norm(), 1e-15);
    EXPECT_LT(e1, e0);
    EXPECT_NEAR(v.z(), 0.9 * 3.0, 1e-12);
  }
}

TEST(BallBounce, SlipNeverReversesAndRollingIsReachedForLowSpeeds) {
  const double r = 0.02;
  Vec3 v(1.0, 0.0, -3.0);  // slow tangential speed, large normal impulse: ends rolling
  Vec3 w = Vec3::Zero();
  tb::applyImpact({0.9, 0.5}, r, Vec3::UnitZ(), Vec3::Zero(), v, w);
  const Vec3 slip = v + w.cross(-r * Vec3::UnitZ());
  EXPECT_NEAR(slip.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.x(), 0.6, 1e-12);  // 3/5 of the slip speed remains (hollow sphere)
  EXPECT_GT(w.y(), 0.0);           // gains topspin
}

TEST(BallRacket, MovingRacketReturnsTheBall) {
  // Frictionless head-on hit: v_out = -e v_in + (1 + e) V.
  tb::RacketParams p;
  p.impact.friction = 0.0;
  Vec3 v(5.0, 0.0, 0.0);
  Vec3 w = Vec3::Zero();
  tb::racketRebound(p, 0.02, Vec3(-1, 0, 0), Vec3(-2.0, 0, 0), v, w);
  EXPECT_NEAR(v.x(), -p.impact.restitution * 5.0 + (1 + p.impact.restitution) * -2.0, 1e-12);
}

TEST(BallServe, IsDeterministicBySeedAndVaries) {
  const tb::BallConfig c = tb::loadBallConfig(std::string(TT_CONFIG_DIR) + "/ball.yaml");
  const auto a = tb::generateServe(c.model, c.serve, 42);
  const auto b = tb::generateServe(c.model, c.serve, 42);
  const auto d = tb::generateServe(c.model, c.serve, 43);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.spin, b.spin);
  EXPECT_NE(a.velocity, d.velocity);
}

TEST(BallServe, ServesArePhysicallyValidByAnIndependentCheck) {
  const tb::BallConfig c = tb::loadBallConfig(std::string(TT_CONFIG_DIR) + "/ball.yaml");
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto s = tb::generateServe(c.model, c.serve, seed);
    EXPECT_LT(s.position.x(), 0.0);
    EXPECT_GT(s.velocity.x(), 0.0);
    const double duration = 2.0;
    const auto traj = tb::sampleTrajectory(c.model, s, 1000.0, duration);
    ASSERT_FALSE(traj.bounces.empty()) << "seed " << seed;
    const auto& bounce = traj.bounces.front();
    EXPECT_GT(bounce.position.x(), 0.0) << "seed " << seed;
    EXPECT_TRUE(c.model.table.onTable(bounce.position.x(), bounce.position.y()));
    // Crosses the stroke plane after the bounce, above the table level.
    bool crossed = false;
    for (std::size_t i = 1; i < traj.samples.size(); ++i) {
      const auto& p = traj.samples[i - 1].state.position;
      const auto& q = traj.samples[i].state.position;
      if (p.x() < 0.0 && q.x() >= 0.0) {
        EXPECT_GT(q.z(), c.model.table.net_height) << "seed " << seed;
      }
      if (p.x() < c.serve.stroke_plane_x && q.x() >= c.serve.stroke_plane_x) {
        crossed = true;
        EXPECT_EQ(traj.samples[i].bounces, 1) << "seed " << seed;
        EXPECT_GT(q.z(), 0.0);
        break;
      }
    }
    EXPECT_TRUE(crossed) << "seed " << seed;
  }
}

TEST(BallConfig, LoadsTheDefaultsAndNamesBadValues) {
  const tb::BallConfig c = tb::loadBallConfig(std::string(TT_CONFIG_DIR) + "/ball.yaml");
  EXPECT_NEAR(c.model.flight.drag_kd, 0.1414, 1e-12);
  EXPECT_NEAR(c.model.table.length, 2.74, 1e-12);
  const auto bad = tt::config::Reader::fromString(
      "flight: {gravity: 9.8, drag_kd: -1, magnus_km: 0, step_s: 0.001}\n", "bad.yaml");
  try {
    (void)tb::readBallConfig(bad);
    FAIL() << "no error";
  } catch (const tt::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("drag_kd"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

TEST(BallServe, ImpossibleRangesGiveAClearError) {
  tb::BallModel m;
  tb::ServeRange r;
  r.speed = {0.5, 0.6};  // never reaches the net
  r.max_attempts = 20;
  EXPECT_THROW((void)tb::generateServe(m, r, 1), tb::ServeError);
}
