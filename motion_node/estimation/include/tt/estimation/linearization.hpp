// Linearisation of the ball's flight and bounce for the estimator's
// covariance propagation: state x = (position, velocity, spin), 9x9 matrices.
#pragma once

#include <Eigen/Core>

#include "tt/ball/trajectory.hpp"

namespace tt::estimation {

inline constexpr int kStateSize = 9;
using Mat9 = Eigen::Matrix<double, kStateSize, kStateSize>;
using Vec9 = Eigen::Matrix<double, kStateSize, 1>;

/// Transition matrix of dx/dt = (v, a(v, w), 0) over dt, linearised at
/// (v, w) (second-order expansion of the matrix exponential).
[[nodiscard]] Mat9 flightTransition(const ball::FlightParams& p, const ball::Vec3& v,
                                    const ball::Vec3& spin, double dt) noexcept;

/// Saltation matrix of a table bounce: maps a perturbation just before the
/// contact to one just after, including the shift of the contact time
/// (guard z = r). `before` and `after` are the states at the contact.
[[nodiscard]] Mat9 bounceSaltation(const ball::BallModel& model, const ball::BallState& before,
                                   const ball::BallState& after) noexcept;

/// Change of the state just after a bounce per metre of contact height
/// (the table, or the height where the deformed ball turns, higher by dh is
/// the ball lower by dh at the guard): -(S - I) e_z for the bounce's
/// saltation matrix S.
[[nodiscard]] Vec9 bounceHeightSensitivity(const Mat9& saltation) noexcept;

/// White-acceleration process noise over dt for a noise density q
/// (m/s^2/sqrt(Hz)), plus a spin random walk of density q_spin (rad/s/sqrt(s)).
[[nodiscard]] Mat9 processNoise(double q, double q_spin, double dt) noexcept;

}  // namespace tt::estimation
