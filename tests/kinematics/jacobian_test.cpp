#include <gtest/gtest.h>

#include <random>

#include "test_model.hpp"
#include "tt/geometry/pose.hpp"
#include "tt/kinematics/forward_kinematics.hpp"

namespace tt::kinematics {
namespace {

// Twist from central finite differences of FK along joint i:
// v = dp/dq_i, omega from (R(q+h) R(q-h)^T) / 2h.
Twist numericColumn(const ArmModel& model, const JointVector& q, int i) {
  constexpr double h = 1e-6;
  JointVector qp = q;
  JointVector qm = q;
  qp(i) += h;
  qm(i) -= h;
  const Transform tp = racketPose(model, qp);
  const Transform tm = racketPose(model, qm);
  Twist col;
  col.head<3>() = (tp.translation() - tm.translation()) / (2 * h);
  col.tail<3>() = geometry::rotationLog(tp.linear() * tm.linear().transpose()) / (2 * h);
  return col;
}

TEST(Jacobian, EveryColumnMatchesFiniteDifferencesAtRandomConfigurations) {
  const ArmModel& model = testing::defaultArm();
  std::mt19937 rng(42);
  KinematicsData data;
  Jacobian jacobian;
  for (int k = 0; k < 500; ++k) {
    const JointVector q = testing::randomConfiguration(model, rng);
    forwardKinematics(model, q, data);
    racketJacobianWorld(data, jacobian);
    for (int i = 0; i < kJointCount; ++i) {
      const Twist numeric = numericColumn(model, q, i);
      EXPECT_LT((jacobian.col(i) - numeric).cwiseAbs().maxCoeff(), 1e-7)
          << "config " << k << " column " << i;
    }
  }
}

TEST(Jacobian, ShoulderFrameJacobianIsTheRotatedWorldJacobian) {
  const ArmModel& model = testing::defaultArm();
  std::mt19937 rng(4);
  KinematicsData data;
  Jacobian world;
  Jacobian shoulder;
  for (int k = 0; k < 50; ++k) {
    const JointVector q = testing::randomConfiguration(model, rng);
    forwardKinematics(model, q, data);
    racketJacobianWorld(data, world);
    racketJacobianShoulder(model, data, shoulder);
    // The racket velocity seen in S, from finite differences of the pose in S.
    const Transform s_inv = model.shoulderInWorld().inverse();
    for (int i = 0; i < kJointCount; ++i) {
      constexpr double h = 1e-6;
      JointVector qp = q;
      JointVector qm = q;
      qp(i) += h;
      qm(i) -= h;
      const Vector3 v = ((s_inv * racketPose(model, qp)).translation() -
                         (s_inv * racketPose(model, qm)).translation()) /
                        (2 * h);
      EXPECT_LT((shoulder.col(i).head<3>() - v).norm(), 1e-7);
    }
    EXPECT_NEAR(shoulder.norm(), world.norm(), 1e-12);  // a rotation keeps norms
  }
}

TEST(Jacobian, FrameTransformsAreRigid) {
  const ArmModel& model = testing::defaultArm();
  std::mt19937 rng(8);
  KinematicsData data;
  for (int k = 0; k < 50; ++k) {
    forwardKinematics(model, testing::randomConfiguration(model, rng), data);
    for (const auto& frame : data.frames) {
      EXPECT_LT((frame.linear() * frame.linear().transpose() - Matrix3::Identity()).norm(), 1e-12);
      EXPECT_NEAR(frame.linear().determinant(), 1.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace tt::kinematics
