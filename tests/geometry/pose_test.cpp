#include "tt/geometry/pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tt/geometry/euler_zyz.hpp"

namespace tt::geometry {
namespace {

TEST(Pose, DhTransformIsTheProductOfItsFourFactors) {
  const double theta = 0.7, d = 0.3, a = 0.1, alpha = -1.2;
  Transform expected = Transform::Identity();
  expected.rotate(Eigen::AngleAxisd(theta, Vector3::UnitZ()));
  expected.translate(Vector3{0, 0, d});
  expected.translate(Vector3{a, 0, 0});
  expected.rotate(Eigen::AngleAxisd(alpha, Vector3::UnitX()));
  EXPECT_LT((dhTransform(theta, d, a, alpha).matrix() - expected.matrix()).norm(), 1e-14);
}

TEST(Pose, RpyIsFixedAxesXyz) {
  const Vector3 rpy{0.1, -0.4, 2.0};
  const Matrix3 expected =
      (Eigen::AngleAxisd(rpy.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vector3::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Vector3::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((rotationFromRpy(rpy) - expected).norm(), 1e-14);
  const Transform t = makeTransform(expected, Vector3{1, 2, 3});
  EXPECT_EQ(t.translation(), Vector3(1, 2, 3));
}

TEST(Pose, RotationLogInvertsAngleAxisIncludingNearZeroAndPi) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const double angle : {0.0, 1e-9, 1e-4, 0.5, 2.0, 3.1, 3.14159, std::numbers::pi - 1e-9}) {
    for (int i = 0; i < 20; ++i) {
      const Vector3 axis = Vector3{u(rng), u(rng), u(rng)}.normalized();
      const Matrix3 r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      const Vector3 log = rotationLog(r);
      ASSERT_TRUE(log.allFinite());
      EXPECT_LT((Eigen::AngleAxisd(log.norm(), log.normalized()).toRotationMatrix() - r).norm() *
                    (angle > 0 ? 1.0 : 0.0),
                1e-8)
          << angle;
      EXPECT_NEAR(log.norm(), angle, 1e-8);
    }
  }
}

TEST(Pose, OrientationErrorRotatesActualOntoDesired) {
  const Matrix3 actual = rotationFromZyz({0.3, 1.0, -0.5});
  const Vector3 delta{0.01, -0.02, 0.015};
  const Matrix3 desired = Eigen::AngleAxisd(delta.norm(), delta.normalized()) * actual;
  EXPECT_LT((orientationError(desired, actual) - delta).norm(), 1e-14);
}

}  // namespace
}  // namespace tt::geometry
