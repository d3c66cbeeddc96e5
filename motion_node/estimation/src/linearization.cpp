#include "tt/estimation/linearization.hpp"

namespace tt::estimation {

Mat6 flightTransition(const ball::FlightParams& p, const ball::Vec3& v, const ball::Vec3& spin,
                      double dt) noexcept {
  // d/dt (dp, dv) = [[0, I], [0, A]] (dp, dv); exp to second order in dt.
  const Eigen::Matrix3d a = ball::flightAccelerationJacobian(p, v, spin);
  const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
  Mat6 f;
  f.topLeftCorner<3, 3>() = i3;
  f.topRightCorner<3, 3>() = dt * i3 + 0.5 * dt * dt * a;
  f.bottomLeftCorner<3, 3>().setZero();
  f.bottomRightCorner<3, 3>() = i3 + dt * a + 0.5 * dt * dt * (a * a);
  return f;
}

Mat6 bounceSaltation(const ball::BallModel& model, const ball::BallState& before,
                     const ball::BallState& after) noexcept {
  // Jacobian of the velocity map by central differences (linear model: exact).
  Eigen::Matrix3d dv;
  const double r = model.table.ball_radius;
  for (int k = 0; k < 3; ++k) {
    ball::BallState plus = before;
    ball::BallState minus = before;
    const double h = 1e-6 * std::max(1.0, std::abs(before.velocity[k]));
    plus.velocity[k] += h;
    minus.velocity[k] -= h;
    model.bounce.apply(plus, r);
    model.bounce.apply(minus, r);
    dv.col(k) = (plus.velocity - minus.velocity) / (2.0 * h);
  }
  Mat6 b = Mat6::Identity();
  b.bottomRightCorner<3, 3>() = dv;
  // Saltation: S = B + (f+ - B f-) n^T / (n^T f-), guard z, n = e_z.
  Vec6 f_minus;
  f_minus << before.velocity, ball::flightAcceleration(model.flight, before.velocity, before.spin);
  Vec6 f_plus;
  f_plus << after.velocity, ball::flightAcceleration(model.flight, after.velocity, after.spin);
  const double vz = before.velocity.z();
  if (std::abs(vz) < 1e-6) {
    return b;
  }
  Mat6 s = b;
  s.col(2) += (f_plus - b * f_minus) / vz;
  return s;
}

Mat6 processNoise(double q, double dt) noexcept {
  const double q2 = q * q;
  const Eigen::Matrix3d i3 = Eigen::Matrix3d::Identity();
  Mat6 m;
  m.topLeftCorner<3, 3>() = q2 * dt * dt * dt / 3.0 * i3;
  m.topRightCorner<3, 3>() = q2 * dt * dt / 2.0 * i3;
  m.bottomLeftCorner<3, 3>() = q2 * dt * dt / 2.0 * i3;
  m.bottomRightCorner<3, 3>() = q2 * dt * i3;
  return m;
}

}  // namespace tt::estimation
