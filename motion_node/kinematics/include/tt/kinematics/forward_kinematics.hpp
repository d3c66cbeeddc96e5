// Forward kinematics of every DH frame and the racket, and the analytic
// geometric Jacobian of the racket frame. All outputs go into a caller-owned
// KinematicsData (no allocation).
#pragma once

#include <array>

#include "tt/kinematics/arm_model.hpp"
#include "tt/kinematics/types.hpp"

namespace tt::kinematics {

/// Scratch and results of forwardKinematics(); reuse one per thread.
struct KinematicsData {
  /// frames[0] is the DH base frame 0, frames[i] the frame after joint i, all in world.
  std::array<Transform, kJointCount + 1> frames{};
  Transform racket = Transform::Identity();  ///< racket frame R in world
};

/// Computes data.frames and data.racket for joint angles q.
void forwardKinematics(const ArmModel& model, const JointVector& q, KinematicsData& data) noexcept;

/// The racket pose in world for q (convenience; uses a local KinematicsData).
Transform racketPose(const ArmModel& model, const JointVector& q) noexcept;

/// Geometric Jacobian of the racket frame origin in world: twist (v, omega) = J qdot.
/// Column i is [z_i x (p_racket - o_i); z_i] with z_i, o_i the axis and origin of
/// frame i (joint i+1 turns about z_i). Needs forwardKinematics() on `data` first.
void racketJacobianWorld(const KinematicsData& data, Jacobian& jacobian) noexcept;

/// The same Jacobian expressed in the shoulder frame S (paper, section 3.1).
void racketJacobianShoulder(const ArmModel& model, const KinematicsData& data,
                            Jacobian& jacobian) noexcept;

}  // namespace tt::kinematics
