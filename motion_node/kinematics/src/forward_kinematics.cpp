#include "tt/kinematics/forward_kinematics.hpp"

#include <cmath>

namespace tt::kinematics {

void forwardKinematics(const ArmModel& model, const JointVector& q, KinematicsData& data) noexcept {
  data.frames[0] = model.baseInWorld();
  for (int i = 0; i < kJointCount; ++i) {
    const DhParameters& dh = model.dh()[static_cast<std::size_t>(i)];
    const double ct = std::cos(q(i) + dh.theta_offset);
    const double st = std::sin(q(i) + dh.theta_offset);
    const double ca = dh.cos_alpha;
    const double sa = dh.sin_alpha;
    // A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), applied as rotation + translation.
    Matrix3 rot;
    rot << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
    const Vector3 trans{dh.a * ct, dh.a * st, dh.d};
    const Transform& prev = data.frames[static_cast<std::size_t>(i)];
    Transform& next = data.frames[static_cast<std::size_t>(i) + 1];
    next.linear() = prev.linear() * rot;
    next.translation() = prev.translation() + prev.linear() * trans;
    next.makeAffine();
  }
  const Transform& flange = data.frames[kJointCount];
  data.racket.linear() = flange.linear() * model.racketInFlange().linear();
  data.racket.translation() =
      flange.translation() + flange.linear() * model.racketInFlange().translation();
  data.racket.makeAffine();
}

Transform racketPose(const ArmModel& model, const JointVector& q) noexcept {
  KinematicsData data;
  forwardKinematics(model, q, data);
  return data.racket;
}

void racketJacobianWorld(const KinematicsData& data, Jacobian& jacobian) noexcept {
  const Vector3 tip = data.racket.translation();
  for (int i = 0; i < kJointCount; ++i) {
    const Transform& frame = data.frames[static_cast<std::size_t>(i)];
    const Vector3 axis = frame.linear().col(2);
    jacobian.block<3, 1>(0, i) = axis.cross(tip - frame.translation());
    jacobian.block<3, 1>(3, i) = axis;
  }
}

void racketJacobianShoulder(const ArmModel& model, const KinematicsData& data,
                            Jacobian& jacobian) noexcept {
  racketJacobianWorld(data, jacobian);
  const Matrix3 shoulder_from_world = model.shoulderInWorld().linear().transpose();
  jacobian.topRows<3>() = shoulder_from_world * jacobian.topRows<3>();
  jacobian.bottomRows<3>() = shoulder_from_world * jacobian.bottomRows<3>();
}

}  // namespace tt::kinematics
