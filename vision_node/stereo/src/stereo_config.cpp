#include "tt/stereo/stereo_config.hpp"

namespace tt::stereo {
namespace {

Eigen::Vector3d readPoint(const tt::config::Reader& r, std::string_view key,
                          const Eigen::Vector3d& fallback) {
  if (!r.has(key)) return fallback;
  const auto v = r.getVector<double>(key, 3);
  for (double x : v) {
    if (!(x > -100.0 && x < 100.0)) r.fail(key, "coordinates must be within +-100 m");
  }
  return {v[0], v[1], v[2]};
}

}  // namespace

StereoConfig readStereoConfig(const tt::config::Reader& s) {
  StereoConfig c;
  c.max_epipolar_px = s.getOr<double>("max_epipolar_px", c.max_epipolar_px, 0.01, 100.0);
  c.max_reprojection_px =
      s.getOr<double>("max_reprojection_px", c.max_reprojection_px, 0.01, 100.0);
  c.refine_iterations = s.getOr<int>("refine_iterations", c.refine_iterations, 0, 100);
  c.ball_radius_m = s.getOr<double>("ball_radius_m", c.ball_radius_m, 0.001, 1.0);
  c.max_radius_error = s.getOr<double>("max_radius_error", c.max_radius_error, 0.01, 10.0);
  c.min_world = readPoint(s, "min_world", c.min_world);
  c.max_world = readPoint(s, "max_world", c.max_world);
  if ((c.min_world.array() >= c.max_world.array()).any()) {
    s.fail("min_world", "must be below max_world in every coordinate");
  }
  return c;
}

StereoConfig loadStereoConfig(const std::string& path) {
  const auto root = tt::config::Reader::loadFile(path);
  const auto stereo = root.child("stereo");
  StereoConfig c = readStereoConfig(stereo);
  stereo.finish();
  return c;
}

}  // namespace tt::stereo
