// Safety on the reference path: every commanded joint position respects the
// joint's position range, velocity limit and acceleration limit, whatever the
// planner asks for; and a deceleration-to-hold ramp at the acceleration
// limits for controlled stops. Fixed-size state, no allocation.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "tt/servo/servo_config.hpp"

namespace tt::servo {

class ReferenceLimiter {
 public:
  struct Limit {
    double min = 0, max = 0, velocity = 0, acceleration = 0;
  };

  ReferenceLimiter() = default;
  ReferenceLimiter(const ServoConfig& config) noexcept
      : count_(config.joint_count), dt_(toSeconds(config.period)) {
    for (std::size_t i = 0; i < count_; ++i) {
      const JointConfig& j = config.joints[i];
      limit_[i] = {j.min_rad, j.max_rad, j.max_velocity, j.max_acceleration};
    }
  }

  /// Starts from rest at `q` (the drives' actual positions).
  void reset(const JointVector& q) noexcept {
    q_ = q;
    v_ = {};
  }

  /// Resumes from a moving state: position `q`, velocity `v` (a reference
  /// taken over mid-motion, or a state rebuilt from two commanded samples).
  void reset(const JointVector& q, const JointVector& v) noexcept {
    q_ = q;
    v_ = v;
  }

  /// The next commanded position towards `desired`: velocity clamped to the
  /// limit and to what can still stop before the range's ends, change of
  /// velocity to the acceleration limit, position to the range. NaN desired
  /// positions hold the joint (decelerating).
  const JointVector& step(const JointVector& desired) noexcept {
    for (std::size_t i = 0; i < count_; ++i) {
      const double want = std::isfinite(desired[i]) ? (desired[i] - q_[i]) / dt_ : 0.0;
      advance(i, want);
    }
    return q_;
  }

  /// One step of the controlled stop: every joint slows at its acceleration
  /// limit towards zero velocity. Returns true once all joints are still.
  bool decelerate() noexcept {
    bool still = true;
    for (std::size_t i = 0; i < count_; ++i) {
      advance(i, 0.0);
      still = still && v_[i] == 0.0;
    }
    return still;
  }

  [[nodiscard]] const JointVector& position() const noexcept { return q_; }
  [[nodiscard]] const JointVector& velocity() const noexcept { return v_; }
  [[nodiscard]] double maxSpeed() const noexcept {
    double m = 0;
    for (std::size_t i = 0; i < count_; ++i) m = std::max(m, std::abs(v_[i]));
    return m;
  }
  [[nodiscard]] const Limit& limit(std::size_t i) const noexcept { return limit_[i]; }

 private:
  void advance(std::size_t i, double wanted_velocity) noexcept {
    const Limit& l = limit_[i];
    const double a = l.acceleration;
    // Fastest speed from which the joint can still stop inside its range at
    // this step size: v dt / 2 + v^2 / (2a) <= distance to the end, less
    // a dt^2 / 8 for a velocity between multiples of a dt.
    const double h = 0.5 * a * dt_;
    const double margin = 0.125 * a * dt_ * dt_;
    const double up = -h + std::sqrt(h * h + 2.0 * a * std::max(0.0, l.max - q_[i] - margin));
    const double down = h - std::sqrt(h * h + 2.0 * a * std::max(0.0, q_[i] - l.min - margin));
    double v = std::clamp(wanted_velocity, -l.velocity, l.velocity);
    v = std::clamp(v, down, up);
    v = std::clamp(v, v_[i] - a * dt_, v_[i] + a * dt_);
    double q = q_[i] + v * dt_;
    if (q > l.max || q < l.min) {
      q = std::clamp(q, l.min, l.max);
      v = (q - q_[i]) / dt_;
    }
    q_[i] = q;
    v_[i] = v;
  }

  std::size_t count_ = 0;
  double dt_ = 0.003;
  std::array<Limit, kMaxJoints> limit_{};
  JointVector q_{};
  JointVector v_{};
};

}  // namespace tt::servo
