// ZYZ Euler angles (alpha, beta, gamma): R = Rz(alpha) * Ry(beta) * Rz(gamma),
// the racket orientation parameters of the paper (section 4.4).
//
// The rate map: omega = T(euler) * euler_dot with
//   T = [ 0  -sin(a)  cos(a) sin(b) ]
//       [ 0   cos(a)  sin(a) sin(b) ]
//       [ 1   0       cos(b)        ]
// det(T) = -sin(b): at beta = 0 or pi the first and third axes coincide, so the
// inverse map does not exist. Those cases are reported (EulerStatus::Singular)
// and answered with the minimum-norm least-squares rates instead of NaN.
#pragma once

#include <Eigen/Core>

namespace tt::geometry {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

/// |sin(beta)| below this counts as the gimbal-lock singularity.
inline constexpr double kEulerSingularSin = 1e-9;

enum class EulerStatus {
  Ok,        ///< unique answer
  Singular,  ///< beta = 0 or pi: alpha and gamma only determined as a sum/difference
};

/// Elementary rotations about the frame axes.
Matrix3 rotX(double angle) noexcept;
Matrix3 rotY(double angle) noexcept;
Matrix3 rotZ(double angle) noexcept;

/// R = Rz(alpha) Ry(beta) Rz(gamma) for euler = (alpha, beta, gamma).
Matrix3 rotationFromZyz(const Vector3& euler) noexcept;

/// The ZYZ angles of R with beta in [0, pi]. At the singularity the split
/// between alpha and gamma is arbitrary: alpha is set to 0 and the status says so.
EulerStatus zyzFromRotation(const Matrix3& rotation, Vector3& euler) noexcept;

/// The ZYZ angles of R closest to `near` (e.g. the previous sample of a
/// trajectory): both beta branches (beta, -beta) and 2*pi shifts of every
/// angle are considered, so a planned Euler path never jumps by 2*pi. At the
/// singularity the alpha/gamma split keeps alpha = near.alpha.
EulerStatus zyzFromRotationNear(const Matrix3& rotation, const Vector3& near,
                                Vector3& euler) noexcept;

/// T(euler): omega = T * euler_rates (omega in the frame R is expressed in).
Matrix3 zyzRateMatrix(const Vector3& euler) noexcept;

/// Time derivative of T along euler_rates: omega_dot = T * euler_acc + Tdot * euler_rates.
Matrix3 zyzRateMatrixDerivative(const Vector3& euler, const Vector3& euler_rates) noexcept;

/// omega = T(euler) * euler_rates.
Vector3 angularVelocityFromZyzRates(const Vector3& euler, const Vector3& euler_rates) noexcept;

/// euler_rates = T^-1 omega. At the singularity returns the minimum-norm
/// least-squares solution (the omega component along the lost axis is dropped)
/// and EulerStatus::Singular.
EulerStatus zyzRatesFromAngularVelocity(const Vector3& euler, const Vector3& omega,
                                        Vector3& euler_rates) noexcept;

}  // namespace tt::geometry
