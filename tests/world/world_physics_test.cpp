// The world's own physics (config/world.yaml physics:): the section loads and
// rejects bad values naming file, key and value; each ball's variation is
// seeded and inside its ranges; --same-physics is ball.yaml's model bit for
// bit; a perturbed ball departs from the nominal model by exactly its offsets;
// the truth folder's physics.yaml round-trips exactly.
#include "tt/world/world_physics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "tt/ball/flight_model.hpp"
#include "tt/core/config.hpp"
#include "tt/world/ball_states.hpp"
#include "tt/world/serve_plan.hpp"
#include "tt/world/truth_file.hpp"
#include "tt/world/world_config.hpp"

namespace {

namespace tb = tt::ball;
namespace tw = tt::world;
using tb::Vec3;

const std::string kWorldYaml = std::string(TT_CONFIG_DIR) + "/world.yaml";

std::string worldText(const std::string& from = "", const std::string& to = "") {
  std::ifstream in(kWorldYaml);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

std::string errorOf(const std::string& yaml) {
  try {
    const auto root = tt::config::Reader::fromString(yaml, "my_world.yaml");
    (void)tw::readWorldConfig(root, TT_CONFIG_DIR);
    root.finish();
  } catch (const tt::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

bool inRange(double v, const tb::Range& r) {
  return v >= r.min - 1e-12 && v <= r.max + 1e-12;
}

// ball.yaml's model as the nominal world, with fixed (zero-width) offsets.
tw::WorldPhysics fixedOffsets(const tw::WorldConfig& c) {
  tw::WorldPhysics p = tw::samePhysics(c.ball);
  p.same_as_ball_config = false;
  p.variation.seed = 3;
  p.variation.restitution = {0.05, 0.05};
  p.variation.friction = {0.04, 0.04};
  p.variation.drag = {0.10, 0.10};
  p.variation.spin_decay = {0.5, 0.5};
  p.variation.bounce_velocity = {0.02, 0.02};
  return p;
}

}  // namespace

TEST(WorldPhysics, TheDefaultFileHasItsOwnPhysicsApartFromBallYaml) {
  const tw::WorldConfig c = tw::loadWorldConfig(kWorldYaml);
  const tw::WorldPhysics& p = c.physics;
  EXPECT_FALSE(p.same_as_ball_config);
  EXPECT_DOUBLE_EQ(p.model.flight.drag_kd, 0.1212);
  EXPECT_DOUBLE_EQ(p.model.flight.magnus_km, 0.00145);
  EXPECT_DOUBLE_EQ(p.model.flight.spin_decay, 0.1);
  EXPECT_EQ(p.model.bounce.kind, tb::BounceKind::kSpin);
  EXPECT_DOUBLE_EQ(p.model.bounce.spin.restitution, 0.94);
  EXPECT_DOUBLE_EQ(p.racket.impact.restitution, 0.80);
  EXPECT_DOUBLE_EQ(p.variation.drag.min, -0.05);
  EXPECT_DOUBLE_EQ(p.variation.bounce_velocity.max, 0.04);
  // The robot's model is another one, and the table is the same.
  EXPECT_NE(p.model.flight.drag_kd, c.ball.model.flight.drag_kd);
  EXPECT_NE(p.model.flight.magnus_km, c.ball.model.flight.magnus_km);
  // Both use the spin bounce law (ball.yaml since session 7), with their own restitution.
  EXPECT_NE(p.model.bounce.spin.restitution, c.ball.model.bounce.spin.restitution);
  EXPECT_DOUBLE_EQ(p.model.table.ball_radius, c.ball.model.table.ball_radius);
  EXPECT_DOUBLE_EQ(p.model.table.length, c.ball.model.table.length);
}

TEST(WorldPhysics, BadValuesAreRefusedNamingFileKeyAndValue) {
  auto msg = errorOf(worldText("drag_kd: 0.1212", "drag_kd: -0.5"));
  EXPECT_NE(msg.find("my_world.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("world.physics.flight.drag_kd"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-0.5"), std::string::npos) << msg;
  msg = errorOf(worldText("spin_decay: 0.1", "spin_decay: fast"));
  EXPECT_NE(msg.find("world.physics.flight.spin_decay"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fast"), std::string::npos) << msg;
  msg = errorOf(worldText("      model: spin", "      model: impulse"));
  EXPECT_NE(msg.find("world.physics.bounce.model"), std::string::npos) << msg;
  EXPECT_NE(msg.find("impulse"), std::string::npos) << msg;
  msg = errorOf(worldText("restitution: [-0.03, 0.03]", "restitution: [0.03, -0.03]"));
  EXPECT_NE(msg.find("world.physics.variation.restitution"), std::string::npos) << msg;
  EXPECT_NE(msg.find("min is above max"), std::string::npos) << msg;
  // 0.94 + 0.1 would rebound a ball faster than it came.
  msg = errorOf(worldText("restitution: [-0.03, 0.03]", "restitution: [-0.03, 0.1]"));
  EXPECT_NE(msg.find("world.physics.variation.restitution"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(0, 1]"), std::string::npos) << msg;
  msg = errorOf(worldText("friction: [-0.05, 0.05]", "friction: [-0.3, 0.05]"));
  EXPECT_NE(msg.find("world.physics.variation.friction"), std::string::npos) << msg;
  msg = errorOf(worldText("drag: [-0.05, 0.05]", "drag: [-0.05]"));
  EXPECT_NE(msg.find("world.physics.variation.drag"), std::string::npos) << msg;
  msg = errorOf(worldText("      seed: 20261217\n", ""));
  EXPECT_NE(msg.find("world.physics.variation.seed"), std::string::npos) << msg;
  msg = errorOf(worldText("spin_decay: 0.1", "spin_decay: 0.1\n      spin_decy: 3"));
  EXPECT_NE(msg.find("spin_decy"), std::string::npos) << msg;
  msg = errorOf(worldText("  physics:", "  physiks:"));
  EXPECT_NE(msg.find("world.physics"), std::string::npos) << msg;
  EXPECT_EQ(errorOf(worldText()), "");
}

TEST(WorldPhysics, EachBallsVariationIsSeededAndInsideItsRanges) {
  const tw::WorldConfig c = tw::loadWorldConfig(kWorldYaml);
  const tw::WorldPhysics& p = c.physics;
  const tw::PhysicsVariation& v = p.variation;
  const tb::BallModel& nominal = p.model;
  double lo_e = 1.0;
  double hi_e = -1.0;
  std::set<double> drags;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    SCOPED_TRACE(seed);
    const tw::BallPhysics b = tw::ballPhysics(p, seed);
    const double de = b.model.bounce.spin.restitution - nominal.bounce.spin.restitution;
    EXPECT_TRUE(inRange(de, v.restitution)) << de;
    EXPECT_TRUE(inRange(b.model.bounce.spin.friction - nominal.bounce.spin.friction, v.friction));
    EXPECT_TRUE(inRange(b.model.flight.drag_kd / nominal.flight.drag_kd - 1.0, v.drag));
    EXPECT_TRUE(inRange(b.model.flight.spin_decay - nominal.flight.spin_decay, v.spin_decay));
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(inRange(b.model.bounce.velocity_offset[k], v.bounce_velocity));
    }
    // What does not vary, does not.
    EXPECT_EQ(b.model.flight.magnus_km, nominal.flight.magnus_km);
    EXPECT_EQ(b.model.flight.gravity, nominal.flight.gravity);
    EXPECT_EQ(b.racket.impact.restitution, p.racket.impact.restitution);
    // Seeded: the same ball draws the same physics.
    const tw::BallPhysics again = tw::ballPhysics(p, seed);
    EXPECT_EQ(again.model.flight.drag_kd, b.model.flight.drag_kd);
    EXPECT_EQ(again.model.bounce.velocity_offset, b.model.bounce.velocity_offset);
    lo_e = std::min(lo_e, de);
    hi_e = std::max(hi_e, de);
    drags.insert(b.model.flight.drag_kd);
  }
  // It does vary, over most of the range (500 uniform draws).
  EXPECT_LT(lo_e, v.restitution.min + 0.1 * (v.restitution.max - v.restitution.min));
  EXPECT_GT(hi_e, v.restitution.max - 0.1 * (v.restitution.max - v.restitution.min));
  EXPECT_EQ(drags.size(), 500U);
  // Another variation seed, other balls.
  tw::WorldPhysics other = p;
  other.variation.seed += 1;
  EXPECT_NE(tw::ballPhysics(other, 7).model.flight.drag_kd,
            tw::ballPhysics(p, 7).model.flight.drag_kd);
}

TEST(WorldPhysics, SamePhysicsReproducesBallYamlsTrajectoriesBitForBit) {
  tw::WorldConfig c = tw::loadWorldConfig(kWorldYaml);
  tw::useSamePhysics(c);
  c.serve_count = 6;
  c.incoming = tw::IncomingSource::kLauncher;
  const auto serves = tw::planServes(c);
  std::vector<tw::RecordedBall> balls;
  for (const auto& s : serves) {
    SCOPED_TRACE(s.index);
    // The launcher's serve as before issue 12: ball.yaml's model throughout.
    const tb::BallState launch = tb::generateServe(c.ball.model, c.serve, s.seed);
    EXPECT_EQ(s.launch.position, launch.position);
    EXPECT_EQ(s.launch.velocity, launch.velocity);
    EXPECT_EQ(s.launch.spin, launch.spin);
    const auto truth = tb::sampleTrajectory(tw::ballPhysics(c.physics, s.seed).model, s.launch,
                                            c.truth_rate_hz, c.truth_duration_s);
    const auto before =
        tb::sampleTrajectory(c.ball.model, s.launch, c.truth_rate_hz, c.truth_duration_s);
    ASSERT_EQ(truth.samples.size(), before.samples.size());
    for (std::size_t k = 0; k < truth.samples.size(); ++k) {
      ASSERT_EQ(truth.samples[k].state.position, before.samples[k].state.position) << k;
      ASSERT_EQ(truth.samples[k].state.velocity, before.samples[k].state.velocity) << k;
      ASSERT_EQ(truth.samples[k].state.spin, before.samples[k].state.spin) << k;
    }
    tw::RecordedBall b;
    b.entry = balls.size();
    b.id = static_cast<std::int64_t>(1000 + s.index);
    b.state = launch;
    b.state.t = 0.0;
    balls.push_back(b);
  }
  // Rally balls: the sample and its stroke-plane crossings as before.
  const auto now = tw::sampleIncoming(c.physics, balls, 5, 6, 1.25, 3.0, 1.2, "balls");
  const auto old = tw::sampleIncoming(c.ball.model, balls, 5, 6, 1.25, 3.0, 1.2, "balls");
  ASSERT_EQ(now.serves.size(), old.serves.size());
  for (std::size_t i = 0; i < now.serves.size(); ++i) {
    EXPECT_EQ(now.serves[i].seed, old.serves[i].seed);
    EXPECT_EQ(now.serves[i].at_stroke_plane.position, old.serves[i].at_stroke_plane.position);
    EXPECT_EQ(now.serves[i].at_stroke_plane.t, old.serves[i].at_stroke_plane.t);
  }
  // The truth file is byte for byte the one of ball.yaml's model.
  const auto dir = std::filesystem::path(TT_BINARY_DIR) / "world_physics_test";
  std::filesystem::create_directories(dir);
  tw::writeTruth((dir / "a.csv").string(), c.physics, serves, 500.0, 1.0);
  tw::writeTruth((dir / "b.csv").string(), c.ball.model, serves, 500.0, 1.0);
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(slurp(dir / "a.csv"), slurp(dir / "b.csv"));
}

TEST(WorldPhysics, APerturbedBallDiffersFromTheModelByTheConfiguredAmount) {
  const tw::WorldConfig c = tw::loadWorldConfig(kWorldYaml);
  tw::WorldPhysics p = fixedOffsets(c);
  p.model.bounce.kind = tb::BounceKind::kLinear;  // the law these checks are about
  const tb::BallModel& nominal = p.model;
  const tw::BallPhysics b = tw::ballPhysics(p, 42);
  // The linear law: restitution is -k_z, friction takes from k_x, k_y.
  EXPECT_NEAR(b.model.bounce.linear.k.z(), nominal.bounce.linear.k.z() - 0.05, 1e-15);
  EXPECT_NEAR(b.model.bounce.linear.k.x(), nominal.bounce.linear.k.x() - 0.04, 1e-15);
  EXPECT_NEAR(b.model.flight.drag_kd, 1.10 * nominal.flight.drag_kd, 1e-15);
  EXPECT_DOUBLE_EQ(b.model.flight.spin_decay, 0.5);

  // A bounce: the rebound of the perturbed ball against the nominal one, for
  // the same incoming velocity, by the restitution, friction and offset.
  tb::BallState in;
  in.position = Vec3(0.5, 0.0, nominal.table.ball_radius);
  in.velocity = Vec3(4.0, -1.0, -3.0);
  tb::BallState a = in;
  tb::BallState d = in;
  nominal.bounce.apply(a, nominal.table.ball_radius);
  b.model.bounce.apply(d, nominal.table.ball_radius);
  const Vec3 diff = d.velocity - a.velocity;
  EXPECT_NEAR(diff.z(), 0.05 * 3.0 + 0.02, 1e-12);
  EXPECT_NEAR(diff.x(), -0.04 * 4.0 + 0.02, 1e-12);
  EXPECT_NEAR(diff.y(), -0.04 * -1.0 + 0.02, 1e-12);

  // Drag: the acceleration differs by 10 % of the drag term exactly.
  const Vec3 v(5.0, 0.5, 1.0);
  const Vec3 w(0.0, 50.0, 0.0);
  const Vec3 da =
      tb::flightAcceleration(b.model.flight, v, w) - tb::flightAcceleration(nominal.flight, v, w);
  EXPECT_LT((da - (-0.10 * nominal.flight.drag_kd * v.norm() * v)).norm(), 1e-12);

  // Spin decay: over 0.3 s of flight (no table in the way) the spin is the
  // closed form w0 exp(-0.5 t); without Magnus, the flight is unchanged by it.
  tb::BallModel m = b.model;
  m.flight.magnus_km = 0.0;
  tb::BallModel still = m;
  still.flight.spin_decay = 0.0;
  tb::BallState s;
  s.position = Vec3(-1.0, 0.0, 1.5);
  s.velocity = Vec3(4.0, 0.0, 0.5);
  s.spin = Vec3(10.0, -120.0, 30.0);
  tb::BallState t = s;
  tb::FlyOptions opt;
  opt.t_end = 0.3;
  ASSERT_EQ(tb::flyToNextEvent(m, s, opt), tb::FlightEvent::kTimeLimit);
  ASSERT_EQ(tb::flyToNextEvent(still, t, opt), tb::FlightEvent::kTimeLimit);
  EXPECT_LT((s.spin - std::exp(-0.5 * 0.3) * t.spin).norm(), 1e-10);
  EXPECT_EQ(s.position, t.position);
  EXPECT_EQ(s.velocity, t.velocity);
}

TEST(WorldPhysics, TheTruthFoldersRecordRoundTripsExactly) {
  const tw::WorldConfig c = tw::loadWorldConfig(kWorldYaml);
  const auto dir = std::filesystem::path(TT_BINARY_DIR) / "world_physics_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "physics.yaml").string();
  EXPECT_FALSE(tw::readTruthPhysics((dir / "absent.yaml").string()).has_value());
  for (const bool same : {false, true}) {
    SCOPED_TRACE(same);
    const tw::WorldPhysics p = same ? tw::samePhysics(c.ball) : c.physics;
    tw::writeTruthPhysics(path, p);
    const auto back = tw::readTruthPhysics(path);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->same_as_ball_config, same);
    for (std::uint64_t seed : {1ULL, 99ULL, 123456789ULL}) {
      const tw::BallPhysics x = tw::ballPhysics(p, seed);
      const tw::BallPhysics y = tw::ballPhysics(*back, seed);
      EXPECT_EQ(x.model.flight.drag_kd, y.model.flight.drag_kd);
      EXPECT_EQ(x.model.flight.magnus_km, y.model.flight.magnus_km);
      EXPECT_EQ(x.model.flight.spin_decay, y.model.flight.spin_decay);
      EXPECT_EQ(x.model.step_s, y.model.step_s);
      EXPECT_EQ(x.model.bounce.kind, y.model.bounce.kind);
      EXPECT_EQ(x.model.bounce.linear.k, y.model.bounce.linear.k);
      EXPECT_EQ(x.model.bounce.spin.restitution, y.model.bounce.spin.restitution);
      EXPECT_EQ(x.model.bounce.velocity_offset, y.model.bounce.velocity_offset);
      EXPECT_EQ(x.model.table.floor_z, y.model.table.floor_z);
      EXPECT_EQ(x.racket.impact.friction, y.racket.impact.friction);
    }
  }
  std::ofstream(path) << "same_physics: maybe\n";
  EXPECT_THROW((void)tw::readTruthPhysics(path), tt::config::ConfigError);
}
