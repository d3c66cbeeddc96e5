// The posture comfort cost of the redundant IK (paper, section 3.2, after
// Cruse et al. and Muelling et al.):
//
//   phi(theta) = sum_i ((theta_i - theta_ir) / (theta_iM - theta_im))^2
//
// theta_iM / theta_im: upper / lower limit of joint i, theta_ir: its ready
// posture. phi = 0 at the ready posture; it is minimised in the null space.
#pragma once

#include "tt/kinematics/arm_model.hpp"
#include "tt/kinematics/types.hpp"

namespace tt::kinematics {

/// phi(theta), see above.
double comfortCost(const ArmModel& model, const JointVector& q) noexcept;

/// grad phi: 2 (theta_i - theta_ir) / (theta_iM - theta_im)^2.
JointVector comfortGradient(const ArmModel& model, const JointVector& q) noexcept;

/// Joint-limit barrier h(theta) = sum_i ((theta_i - b_i) / m_i)^2 over joints
/// inside the margin m_i = margin_fraction * range_i of a limit (b_i the
/// margin's inner edge), 0 elsewhere. Its gradient pushes joints off their limits.
JointVector limitBarrierGradient(const ArmModel& model, const JointVector& q,
                                 double margin_fraction) noexcept;

}  // namespace tt::kinematics
