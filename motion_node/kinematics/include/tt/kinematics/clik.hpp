// Velocity-level redundant inverse kinematics with closed-loop pose feedback
// (CLIK, paper section 3.2 and its reference [22]):
//
//   qdot = J# (sdot_d + K e) + (I - J# J) lambda grad(phi)
//
// J      : 6x7 geometric Jacobian of the racket in world (forward_kinematics.hpp)
// e      : pose error (p_d - p, log(R_d R^T)) removing the integration drift
// J#     : J^T (J J^T + mu^2 I)^-1, mu = 0 away from singularities (then J# = J+,
//          the Moore-Penrose pseudoinverse); near them mu^2 = mu0^2 (1 - w/w0)^2
//          with w = sqrt(det(J J^T)) the manipulability (Nakamura-Hanafusa damping)
// phi    : comfort cost (comfort.hpp) plus limit_gain times a joint-limit
//          barrier; lambda = -k_null rho I is negative definite (minimises phi),
//          rho = mean_i (theta_iM - theta_im)^2 / 2 scales it to rad/s. A scalar
//          lambda keeps the projected step a descent direction of phi.
//
// Every joint velocity is kept inside bounds built from the position limits
// (never crossed, and braking distance at the acceleration limit), the
// velocity limits and the acceleration limits relative to the previous
// command. The null-space motion is scaled down first when it would leave the
// bounds; if the task motion itself would, the worst joint is held at its
// bound and the task re-solved with the others (saturation in the null space,
// after Flacco et al.); the step then returns Result::Limited.
#pragma once

#include "tt/kinematics/arm_model.hpp"
#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/kinematics/result.hpp"
#include "tt/kinematics/types.hpp"

namespace tt::kinematics {

struct ClikSettings {
  double period = 0.003;                 ///< s, the servo period
  double position_gain = 20.0;           ///< K for the position error, 1/s
  double orientation_gain = 20.0;        ///< K for the orientation error, 1/s
  double null_space_gain = 4.0;          ///< k_null, 1/s
  double limit_margin_fraction = 0.1;    ///< barrier zone: this fraction of each range
  double limit_gain = 0.1;               ///< barrier weight relative to comfort
  double damping_manipulability = 2e-3;  ///< w0: damping starts below this manipulability
  double max_damping = 0.03;             ///< mu0
};

/// The racket state to track at this step, all in world.
struct ClikTarget {
  Vector3 position = Vector3::Zero();
  Matrix3 rotation = Matrix3::Identity();
  Twist velocity = Twist::Zero();  ///< (v, omega) feed-forward
};

/// Scratch and diagnostics of one step (preallocated, reused).
struct ClikWorkspace {
  KinematicsData fk;
  Jacobian jacobian = Jacobian::Zero();
  Twist error = Twist::Zero();  ///< pose error before the step
  double manipulability = 0.0;  ///< sqrt(det(J J^T)) of the full Jacobian
  double damping = 0.0;         ///< mu^2 used in the last solve
  int saturated_joints = 0;     ///< joints held at a bound in the last step
};

/// Per-joint velocity bounds from position, velocity and acceleration limits.
void jointVelocityBounds(const ArmModel& model, const JointVector& q, const JointVector& qd_prev,
                         double period, JointVector& lower, JointVector& upper) noexcept;

/// Solves qdot = z + J# (sdot - J z) inside [lower, upper] with null-space
/// saturation, J and the damping as above. Returns Ok, Damped or Limited.
Result solveRedundant(const ClikSettings& settings, const Jacobian& jacobian, const Twist& sdot,
                      const JointVector& null_velocity, const JointVector& lower,
                      const JointVector& upper, ClikWorkspace& ws, JointVector& qd) noexcept;

/// The null-space velocity lambda grad(phi + limit barrier) at q.
JointVector nullSpaceVelocity(const ArmModel& model, const ClikSettings& settings,
                              const JointVector& q) noexcept;

/// One CLIK step at joint angles q: the joint velocity command qd for this
/// period. qd_prev is the previous command (for the acceleration limit).
Result clikStep(const ArmModel& model, const ClikSettings& settings, ClikWorkspace& ws,
                const ClikTarget& target, const JointVector& q, const JointVector& qd_prev,
                JointVector& qd) noexcept;

/// Settings of the position-level IK.
struct PoseIkSettings {
  int max_iterations = 300;
  double position_tolerance = 1e-7;     ///< m
  double orientation_tolerance = 1e-7;  ///< rad
  double max_joint_step = 0.2;          ///< rad per iteration, keeps the Newton steps local
  double null_space_step = 0.2;         ///< fraction of the comfort step taken per iteration
  double null_space_tolerance = 1e-7;   ///< rad: stop when the null-space motion is this small
};

/// Position-level IK for one racket pose (world): damped Newton iterations of
/// the same redundant solver from `seed`, moving the redundancy toward comfort.
/// Joint limits are never left. Returns Ok, NotConverged or Unreachable.
Result solvePose(const ArmModel& model, const ClikSettings& clik, const PoseIkSettings& settings,
                 ClikWorkspace& ws, const Transform& target, const JointVector& seed,
                 JointVector& q) noexcept;

}  // namespace tt::kinematics
