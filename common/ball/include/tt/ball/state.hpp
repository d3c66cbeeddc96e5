// Ball state and the fixed geometry of the table, in the world frame
// (DESIGN.md section 3: origin at the centre of the table surface, +x toward
// the robot, +z up; SI units).
#pragma once

#include <Eigen/Core>

namespace tt::ball {

using Vec3 = Eigen::Vector3d;

/// Ball centre position (m), velocity (m/s) and spin (rad/s, world frame) at
/// time t (s, relative to whatever epoch the caller uses).
struct BallState {
  double t = 0.0;
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();
};

/// Table and ball dimensions (ITTF standard, DESIGN.md section 3).
struct TableGeometry {
  double length = 2.74;          ///< along x, the table spans [-length/2, length/2]
  double width = 1.525;          ///< along y
  double net_height = 0.1525;    ///< top of the net above the surface, at x = 0
  double net_overhang = 0.1525;  ///< the net extends this far beyond each side line
  double ball_radius = 0.02;
  double floor_z = -0.76;  ///< floor height (table surface at z = 0)

  [[nodiscard]] double halfLength() const { return 0.5 * length; }
  [[nodiscard]] double halfWidth() const { return 0.5 * width; }
  /// True when a ball centre above (x, y) would land on the playing surface.
  [[nodiscard]] bool onTable(double x, double y) const {
    return x >= -halfLength() && x <= halfLength() && y >= -halfWidth() && y <= halfWidth();
  }
};

}  // namespace tt::ball
