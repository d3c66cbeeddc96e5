#include "tt/geometry/pose.hpp"

#include <cmath>

#include "tt/geometry/euler_zyz.hpp"

namespace tt::geometry {

Transform makeTransform(const Matrix3& rotation, const Vector3& translation) noexcept {
  Transform t = Transform::Identity();
  t.linear() = rotation;
  t.translation() = translation;
  return t;
}

Matrix3 rotationFromRpy(const Vector3& rpy) noexcept {
  return rotZ(rpy.z()) * rotY(rpy.y()) * rotX(rpy.x());
}

Transform dhTransform(double theta, double d, double a, double alpha) noexcept {
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double ca = std::cos(alpha);
  const double sa = std::sin(alpha);
  Transform t;
  t.matrix() << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,            //
      0, sa, ca, d,                             //
      0, 0, 0, 1;
  return t;
}

Vector3 rotationLog(const Matrix3& r) noexcept {
  const Vector3 skew{r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)};  // 2 sin(angle) axis
  // atan2 of sine and cosine parts stays accurate at both ends, unlike acos near pi.
  const double angle = std::atan2(0.5 * skew.norm(), 0.5 * (r.trace() - 1.0));
  if (angle < 1e-6) {
    return 0.5 * skew;  // sin(angle) ~ angle: first order is exact to 1e-18
  }
  if (angle < 3.14159) {
    return skew * (0.5 * angle / std::sin(angle));
  }
  // Near pi the skew part vanishes: read the axis from the symmetric part
  // R = 2 a a^T - I (+ O(pi - angle)), taking the largest diagonal for accuracy.
  int k = 0;
  r.diagonal().maxCoeff(&k);
  Vector3 axis = 0.5 * (r.col(k) + r.row(k).transpose());
  axis(k) = r(k, k) + 1.0;
  axis.normalize();
  if (axis.dot(skew) < 0.0) {
    axis = -axis;
  }
  return axis * angle;
}

Vector3 orientationError(const Matrix3& desired, const Matrix3& actual) noexcept {
  return rotationLog(desired * actual.transpose());
}

}  // namespace tt::geometry
