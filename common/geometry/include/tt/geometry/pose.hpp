// Small pose helpers: homogeneous transforms, the Denavit-Hartenberg link
// transform and the rotation error used by closed-loop IK.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tt::geometry {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Transform = Eigen::Isometry3d;

/// A rigid transform from rotation and translation.
Transform makeTransform(const Matrix3& rotation, const Vector3& translation) noexcept;

/// Rotation from roll-pitch-yaw (fixed axes X then Y then Z: R = Rz(yaw) Ry(pitch) Rx(roll)),
/// the convention of config files (URDF style).
Matrix3 rotationFromRpy(const Vector3& rpy) noexcept;

/// Standard DH link transform: Rz(theta) Tz(d) Tx(a) Rx(alpha).
Transform dhTransform(double theta, double d, double a, double alpha) noexcept;

/// The rotation vector (axis * angle, angle in [0, pi]) of R, robust near 0 and pi.
Vector3 rotationLog(const Matrix3& rotation) noexcept;

/// The rotation vector of R_desired * R_actual^T: the angular error, in the
/// frame both are expressed in, that rotates `actual` onto `desired`.
Vector3 orientationError(const Matrix3& desired, const Matrix3& actual) noexcept;

}  // namespace tt::geometry
