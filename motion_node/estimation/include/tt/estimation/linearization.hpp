// Linearisation of the ball's flight and bounce for the estimator's
// covariance propagation: state x = (position, velocity), 6x6 matrices.
#pragma once

#include <Eigen/Core>

#include "tt/ball/trajectory.hpp"

namespace tt::estimation {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/// Transition matrix of dx/dt = (v, a(v)) over dt, linearised at velocity v
/// with a constant A = da/dv (second-order expansion of exp).
[[nodiscard]] Mat6 flightTransition(const ball::FlightParams& p, const ball::Vec3& v,
                                    const ball::Vec3& spin, double dt) noexcept;

/// Saltation matrix of a table bounce: maps a perturbation just before the
/// contact to one just after, including the shift of the contact time
/// (guard z = r). `before` and `after` are the states at the contact.
[[nodiscard]] Mat6 bounceSaltation(const ball::BallModel& model, const ball::BallState& before,
                                   const ball::BallState& after) noexcept;

/// White-acceleration process noise over dt for a noise density q (m/s^2/sqrt(Hz)).
[[nodiscard]] Mat6 processNoise(double q, double dt) noexcept;

}  // namespace tt::estimation
