#include "tt/ball/config.hpp"

#include "tt/core/config.hpp"

namespace tt::ball {
namespace {

using tt::config::Reader;

Vec3 readVec3(const Reader& r, const char* key) {
  const auto v = r.getVector<double>(key, 3);
  return {v[0], v[1], v[2]};
}

Range readRange(const Reader& r, const char* key, double lo, double hi) {
  const auto v = r.getVector<double>(key, 2);
  if (!(v[0] >= lo && v[1] <= hi)) {
    r.fail(key, "must lie within [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  if (v[0] > v[1]) {
    r.fail(key, "must be [min, max] with min <= max");
  }
  return {v[0], v[1]};
}

ImpactParams readImpact(const Reader& r) {
  ImpactParams p;
  p.restitution = r.get<double>("restitution", 0.0, 1.0);
  p.friction = r.get<double>("friction", 0.0, 2.0);
  p.normal_offset = r.getOr<double>("normal_offset", 0.0, -2.0, 2.0);
  return p;
}

}  // namespace

void readBallPhysics(const Reader& root, BallModel& m, RacketParams& racket) {
  const Reader flight = root.child("flight");
  m.flight.gravity = flight.get<double>("gravity", 9.7, 9.9);
  m.flight.drag_kd = flight.get<double>("drag_kd", 0.0, 1.0);
  m.flight.magnus_km = flight.get<double>("magnus_km", 0.0, 0.1);
  m.flight.spin_decay = flight.getOr<double>("spin_decay", 0.0, 0.0, 10.0);
  m.step_s = flight.get<double>("step_s", 1e-5, 0.01);

  const Reader bounce = root.child("bounce");
  m.bounce.kind = bounce.getEnum("model", {"linear", "spin"}) == "spin" ? BounceKind::kSpin
                                                                        : BounceKind::kLinear;
  const Reader linear = bounce.child("linear");
  m.bounce.linear.k = readVec3(linear, "k");
  m.bounce.linear.b = readVec3(linear, "b");
  m.bounce.linear.spin_gain = linear.getOr<double>("spin_gain", 0.0, -2.0, 4.0);
  if (!(m.bounce.linear.k.z() < 0.0)) {
    linear.fail("k", "the z factor must be negative (the ball must leave the table)");
  }
  m.bounce.spin = readImpact(bounce.child("spin"));

  const Reader racket_section = root.child("racket");
  racket.impact = readImpact(racket_section);
}

BallConfig readBallConfig(const Reader& root) {
  BallConfig c;
  BallModel& m = c.model;
  readBallPhysics(root, m, c.racket);

  const Reader table = root.child("table");
  m.table.length = table.get<double>("length", 0.5, 10.0);
  m.table.width = table.get<double>("width", 0.5, 10.0);
  m.table.net_height = table.get<double>("net_height", 0.0, 1.0);
  m.table.net_overhang = table.get<double>("net_overhang", 0.0, 1.0);
  m.table.ball_radius = table.get<double>("ball_radius", 0.01, 0.05);
  m.table.floor_z = table.get<double>("floor_z", -5.0, 0.0);

  const Reader serve = root.child("serve");
  ServeRange& s = c.serve;
  s.x = readRange(serve, "x", -m.table.halfLength() - 3.0, -0.01);
  s.y = readRange(serve, "y", -m.table.halfWidth(), m.table.halfWidth());
  s.z = readRange(serve, "z", m.table.ball_radius, 2.0);
  s.speed = readRange(serve, "speed", 0.5, 40.0);
  s.elevation = readRange(serve, "elevation", -1.2, 1.2);
  s.azimuth = readRange(serve, "azimuth", -0.8, 0.8);
  s.topspin = readRange(serve, "topspin", -1000.0, 1000.0);
  s.sidespin = readRange(serve, "sidespin", -1000.0, 1000.0);
  s.stroke_plane_x = serve.get<double>("stroke_plane_x", 0.0, m.table.halfLength() + 1.0);
  s.min_height_at_plane = serve.get<double>("min_height_at_plane", -0.5, 1.0);
  s.max_attempts = serve.get<int>("max_attempts", 1, 1000000);

  const Reader est = root.child("estimator");
  EstimatorSettings& e = c.estimator;
  e.measurement_sigma_m = est.get<double>("measurement_sigma_m", 1e-5, 0.1);
  e.accel_noise = est.get<double>("accel_noise", 0.0, 100.0);
  e.bounce_velocity_sigma = est.get<double>("bounce_velocity_sigma", 0.0, 5.0);
  e.bounce_height_sigma_m = est.getOr<double>("bounce_height_sigma_m", 0.0, 0.0, 0.05);
  e.gate_chi2 = est.get<double>("gate_chi2", 1.0, 1000.0);
  e.max_consecutive_rejections = est.get<int>("max_consecutive_rejections", 1, 100);
  e.init_velocity_sigma = est.get<double>("init_velocity_sigma", 0.01, 100.0);
  e.init_spin_sigma = est.get<double>("init_spin_sigma", 0.0, 2000.0);
  e.spin_noise = est.get<double>("spin_noise", 0.0, 1000.0);
  e.max_gap_s = est.get<double>("max_gap_s", 0.001, 10.0);
  e.stroke_plane_x = est.get<double>("stroke_plane_x", 0.0, m.table.halfLength() + 1.0);
  e.prediction_horizon_s = est.get<double>("prediction_horizon_s", 0.1, 10.0);
  e.online_bounce_rate = est.getOr<double>("online_bounce_rate", 0.0, 0.0, 1.0);
  e.online_drag_rate = est.getOr<double>("online_drag_rate", 0.0, 0.0, 1.0);
  return c;
}

BallConfig loadBallConfig(const std::string& path) {
  const auto root = tt::config::Reader::loadFile(path);
  BallConfig c = readBallConfig(root);
  root.finish();
  return c;
}

}  // namespace tt::ball
