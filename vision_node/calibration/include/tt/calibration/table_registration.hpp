// Table registration: the world frame (DESIGN.md section 3: origin at the
// centre of the table surface, +x toward the robot, +y to its right, +z up)
// from points of known world position (the table's corners, net posts or
// markers) seen by both cameras. The points are triangulated in the rig's
// current frame and the rigid transform onto their world positions is found
// by least squares (Kabsch/Umeyama); the rig's extrinsics are re-expressed
// in the world frame.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "tt/camera/stereo_rig.hpp"

namespace tt::calibration {

struct RegistrationPoint {
  Eigen::Vector3d world;     // known position, world frame, m
  Eigen::Vector2d left_px;   // distorted pixel in the left image
  Eigen::Vector2d right_px;  // distorted pixel in the right image
};

struct TableRegistration {
  camera::StereoRig rig;            // same cameras, extrinsics now world -> camera
  Eigen::Isometry3d rig_to_world;   // p_world = rig_to_world * p_rig
  std::vector<double> residuals_m;  // per point, after the fit
  double rms_m = 0.0;
  /// Best similarity scale rig -> world; far from 1 means a wrong square
  /// size in the calibration or wrong world coordinates.
  double scale = 1.0;
};

/// The table's four surface corners in world coordinates, in this order:
/// (-1.37, -0.7625), (-1.37, +0.7625), (+1.37, +0.7625), (+1.37, -0.7625), z = 0.
std::array<Eigen::Vector3d, 4> tableCorners();

/// Throws std::invalid_argument with fewer than 3 points, (nearly) collinear
/// world points, or a point the rig cannot triangulate (names its index).
TableRegistration registerTable(const camera::StereoRig& rig,
                                const std::vector<RegistrationPoint>& points);

}  // namespace tt::calibration
