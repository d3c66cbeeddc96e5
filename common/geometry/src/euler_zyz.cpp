#include "tt/geometry/euler_zyz.hpp"

#include <cmath>
#include <numbers>

namespace tt::geometry {
namespace {

// The angle congruent to `angle` modulo 2*pi that is closest to `reference`.
double unwrapNear(double angle, double reference) noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  return angle + kTwoPi * std::round((reference - angle) / kTwoPi);
}

}  // namespace

Matrix3 rotX(double angle) noexcept {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Matrix3 r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

Matrix3 rotY(double angle) noexcept {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Matrix3 r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

Matrix3 rotZ(double angle) noexcept {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Matrix3 r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

Matrix3 rotationFromZyz(const Vector3& euler) noexcept {
  // Rz(a) Ry(b) Rz(g) multiplied out: six trig calls, no matrix products.
  const double ca = std::cos(euler.x());
  const double sa = std::sin(euler.x());
  const double cb = std::cos(euler.y());
  const double sb = std::sin(euler.y());
  const double cg = std::cos(euler.z());
  const double sg = std::sin(euler.z());
  Matrix3 r;
  r << ca * cb * cg - sa * sg, -ca * cb * sg - sa * cg, ca * sb,  //
      sa * cb * cg + ca * sg, -sa * cb * sg + ca * cg, sa * sb,   //
      -sb * cg, sb * sg, cb;
  return r;
}

EulerStatus zyzFromRotation(const Matrix3& r, Vector3& euler) noexcept {
  const double sin_beta = std::hypot(r(0, 2), r(1, 2));
  const double beta = std::atan2(sin_beta, r(2, 2));
  if (sin_beta > kEulerSingularSin) {
    euler = {std::atan2(r(1, 2), r(0, 2)), beta, std::atan2(r(2, 1), -r(2, 0))};
    return EulerStatus::Ok;
  }
  if (r(2, 2) > 0.0) {
    // beta = 0: R = Rz(alpha + gamma).
    euler = {0.0, 0.0, std::atan2(r(1, 0), r(0, 0))};
  } else {
    // beta = pi: R = Rz(alpha - gamma) Ry(pi) = [-c -s 0; -s c 0; 0 0 -1].
    euler = {0.0, std::numbers::pi, std::atan2(r(0, 1), -r(0, 0))};
  }
  return EulerStatus::Singular;
}

EulerStatus zyzFromRotationNear(const Matrix3& r, const Vector3& near, Vector3& euler) noexcept {
  Vector3 principal;
  if (zyzFromRotation(r, principal) == EulerStatus::Singular) {
    // Only alpha + gamma (beta = 0) or alpha - gamma (beta = pi) is fixed:
    // keep alpha where it was and move gamma.
    const double alpha = near.x();
    const bool at_zero = principal.y() < 1.0;
    const double fixed = principal.z();  // the sum (beta = 0) or -difference with alpha = 0
    const double gamma = at_zero ? fixed - alpha : fixed + alpha;
    euler = {alpha, unwrapNear(principal.y(), near.y()), unwrapNear(gamma, near.z())};
    return EulerStatus::Singular;
  }
  // The two equivalent triples: (a, b, g) and (a + pi, -b, g + pi).
  const Vector3 a{unwrapNear(principal.x(), near.x()), unwrapNear(principal.y(), near.y()),
                  unwrapNear(principal.z(), near.z())};
  const Vector3 b{unwrapNear(principal.x() + std::numbers::pi, near.x()),
                  unwrapNear(-principal.y(), near.y()),
                  unwrapNear(principal.z() + std::numbers::pi, near.z())};
  euler = (a - near).squaredNorm() <= (b - near).squaredNorm() ? a : b;
  return EulerStatus::Ok;
}

Matrix3 zyzRateMatrix(const Vector3& euler) noexcept {
  const double ca = std::cos(euler.x());
  const double sa = std::sin(euler.x());
  const double cb = std::cos(euler.y());
  const double sb = std::sin(euler.y());
  Matrix3 t;
  t << 0, -sa, ca * sb, 0, ca, sa * sb, 1, 0, cb;
  return t;
}

Matrix3 zyzRateMatrixDerivative(const Vector3& euler, const Vector3& rates) noexcept {
  const double ca = std::cos(euler.x());
  const double sa = std::sin(euler.x());
  const double cb = std::cos(euler.y());
  const double sb = std::sin(euler.y());
  const double da = rates.x();
  const double db = rates.y();
  Matrix3 t;
  t << 0, -ca * da, -sa * sb * da + ca * cb * db,  //
      0, -sa * da, ca * sb * da + sa * cb * db,    //
      0, 0, -sb * db;
  return t;
}

Vector3 angularVelocityFromZyzRates(const Vector3& euler, const Vector3& rates) noexcept {
  return zyzRateMatrix(euler) * rates;
}

EulerStatus zyzRatesFromAngularVelocity(const Vector3& euler, const Vector3& omega,
                                        Vector3& rates) noexcept {
  const double ca = std::cos(euler.x());
  const double sa = std::sin(euler.x());
  const double cb = std::cos(euler.y());
  const double sb = std::sin(euler.y());
  // Project omega on the three (non-orthogonal) axes, see the header.
  const double in_plane = omega.x() * ca + omega.y() * sa;  // = gamma_dot * sin(beta)
  const double beta_dot = -omega.x() * sa + omega.y() * ca;
  if (std::abs(sb) > kEulerSingularSin) {
    const double gamma_dot = in_plane / sb;
    rates = {omega.z() - gamma_dot * cb, beta_dot, gamma_dot};
    return EulerStatus::Ok;
  }
  // Gimbal lock: the z axis is shared by alpha and gamma (cos(beta) = +-1):
  // omega_z = alpha_dot + cos(beta) gamma_dot, split with minimum norm; the
  // in-plane component along (cos a, sin a, 0) cannot be produced and is dropped.
  const double sign = cb >= 0.0 ? 1.0 : -1.0;
  rates = {0.5 * omega.z(), beta_dot, 0.5 * sign * omega.z()};
  return EulerStatus::Singular;
}

}  // namespace tt::geometry
