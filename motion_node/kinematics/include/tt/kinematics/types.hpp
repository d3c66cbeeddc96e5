// Fixed-size types of the 7-joint arm: no dynamic Eigen sizes anywhere, so
// nothing on the real-time path allocates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tt::kinematics {

inline constexpr int kJointCount = 7;

using JointVector = Eigen::Matrix<double, kJointCount, 1>;
using JointMatrix = Eigen::Matrix<double, kJointCount, kJointCount>;
using Jacobian = Eigen::Matrix<double, 6, kJointCount>;  // rows: linear (3), angular (3)
using Twist = Eigen::Matrix<double, 6, 1>;               // (v, omega)
using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Transform = Eigen::Isometry3d;

}  // namespace tt::kinematics
