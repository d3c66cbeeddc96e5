// Stereo match and triangulation limits (config/vision.yaml, mapping "stereo").
#pragma once

#include <Eigen/Core>
#include <string>

#include "tt/core/config.hpp"

namespace tt::stereo {

struct StereoConfig {
  /// Largest distance (px, undistorted) of either centre from the epipolar
  /// line of the other; beyond it the two detections are not the same ball.
  double max_epipolar_px = 2.0;
  /// Largest RMS reprojection residual (px) of the refined point.
  double max_reprojection_px = 1.5;
  int refine_iterations = 10;
  /// The ball's radius (m) and how far (fraction) each camera's detected
  /// image radius may differ from the one expected at the triangulated depth:
  /// a round orange thing of the wrong size for its distance is not the ball.
  double ball_radius_m = 0.02;
  double max_radius_error = 0.35;
  /// Working volume in world coordinates (m); points outside are rejected.
  Eigen::Vector3d min_world{-3.0, -2.5, -0.3};
  Eigen::Vector3d max_world{4.0, 2.5, 3.0};
};

/// Reads the "stereo" mapping; errors name file, key and value.
StereoConfig readStereoConfig(const tt::config::Reader& stereo);
/// Loads `path` and reads its "stereo" mapping (unknown keys in it rejected).
StereoConfig loadStereoConfig(const std::string& path);

}  // namespace tt::stereo
