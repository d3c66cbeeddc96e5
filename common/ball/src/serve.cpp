#include "tt/ball/serve.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace tt::ball {
namespace {

// SplitMix64: a tiny generator whose output is fixed by its definition, so a
// seed gives the same serve with every compiler and standard library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  double uniform(const Range& r) {
    const double u = static_cast<double>(next() >> 11U) * 0x1.0p-53;
    return r.min + (r.max - r.min) * u;
  }

 private:
  std::uint64_t state_;
};

}  // namespace

bool isValidServe(const BallModel& model, const ServeRange& range, const BallState& initial) {
  if (initial.position.x() >= 0.0 || initial.velocity.x() <= 0.0 ||
      initial.position.z() <= model.table.ball_radius) {
    return false;
  }
  BallState s = initial;
  FlyOptions opt;
  opt.t_end = initial.t + 3.0;
  opt.plane_x = range.stroke_plane_x;
  int bounces = 0;
  for (;;) {
    const FlightEvent ev = flyToNextEvent(model, s, opt);
    if (ev == FlightEvent::kTableBounce) {
      if (s.position.x() <= 0.0 || s.position.x() >= range.stroke_plane_x || ++bounces > 1) {
        return false;
      }
      continue;
    }
    if (ev == FlightEvent::kPlane) {
      if (s.velocity.x() <= 0.0) {
        return false;
      }
      return bounces == 1 && s.position.z() >= range.min_height_at_plane &&
             std::abs(s.position.y()) <= model.table.halfWidth() + 0.3;
    }
    return false;  // net, floor or too slow
  }
}

BallState generateServe(const BallModel& model, const ServeRange& range, std::uint64_t seed) {
  SplitMix64 rng(seed);
  for (int attempt = 0; attempt < range.max_attempts; ++attempt) {
    BallState s;
    s.position = Vec3(rng.uniform(range.x), rng.uniform(range.y), rng.uniform(range.z));
    const double speed = rng.uniform(range.speed);
    const double elevation = rng.uniform(range.elevation);
    const double azimuth = rng.uniform(range.azimuth);
    const Vec3 heading(std::cos(azimuth), std::sin(azimuth), 0.0);
    s.velocity = speed * (std::cos(elevation) * heading + std::sin(elevation) * Vec3::UnitZ());
    const double topspin = rng.uniform(range.topspin);
    const double sidespin = rng.uniform(range.sidespin);
    s.spin = topspin * Vec3::UnitZ().cross(heading) + sidespin * Vec3::UnitZ();
    if (isValidServe(model, range, s)) {
      return s;
    }
  }
  throw ServeError("serve generator: no valid serve in " + std::to_string(range.max_attempts) +
                   " attempts for seed " + std::to_string(seed) +
                   "; widen the serve ranges in the ball config");
}

}  // namespace tt::ball
