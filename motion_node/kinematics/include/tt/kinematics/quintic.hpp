// Quintic polynomial with position, velocity and acceleration given at both
// ends of [0, T]: the boundary conditions of the racket trajectory (paper, 4.4).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>

namespace tt::kinematics {

template <typename Vector>
class Quintic {
 public:
  Quintic() = default;
  Quintic(const Vector& p0, const Vector& v0, const Vector& a0, const Vector& p1, const Vector& v1,
          const Vector& a1, double duration) noexcept
      : duration_(duration) {
    const double t = duration;
    const double t2 = t * t;
    c_[0] = p0;
    c_[1] = v0;
    c_[2] = 0.5 * a0;
    c_[3] = (20.0 * (p1 - p0) - (8.0 * v1 + 12.0 * v0) * t - (3.0 * a0 - a1) * t2) / (2.0 * t2 * t);
    c_[4] = (30.0 * (p0 - p1) + (14.0 * v1 + 16.0 * v0) * t + (3.0 * a0 - 2.0 * a1) * t2) /
            (2.0 * t2 * t2);
    c_[5] = (12.0 * (p1 - p0) - 6.0 * (v1 + v0) * t - (a0 - a1) * t2) / (2.0 * t2 * t2 * t);
  }

  [[nodiscard]] double duration() const noexcept { return duration_; }

  /// Position, velocity and acceleration at time t, clamped to [0, T].
  void evaluate(double t, Vector& p, Vector& v, Vector& a) const noexcept {
    t = std::clamp(t, 0.0, duration_);
    p = c_[0] + t * (c_[1] + t * (c_[2] + t * (c_[3] + t * (c_[4] + t * c_[5]))));
    v = c_[1] + t * (2.0 * c_[2] + t * (3.0 * c_[3] + t * (4.0 * c_[4] + t * 5.0 * c_[5])));
    a = 2.0 * c_[2] + t * (6.0 * c_[3] + t * (12.0 * c_[4] + t * 20.0 * c_[5]));
  }

  [[nodiscard]] Vector position(double t) const noexcept {
    Vector p, v, a;
    evaluate(t, p, v, a);
    return p;
  }

 private:
  std::array<Vector, 6> c_;
  double duration_ = 1.0;
};

}  // namespace tt::kinematics
