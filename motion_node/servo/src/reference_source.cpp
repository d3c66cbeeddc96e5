#include "tt/servo/reference_source.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tt::servo {

JointTrajectoryStreamer::JointTrajectoryStreamer(std::vector<JointVector> samples, Nanos step,
                                                 std::size_t joints)
    : samples_(std::move(samples)), step_(step), joints_(std::min(joints, kMaxJoints)) {
  if (samples_.empty()) throw std::invalid_argument("joint trajectory: no samples");
  if (step_ <= 0) throw std::invalid_argument("joint trajectory: sample step must be positive");
}

JointTrajectoryStreamer JointTrajectoryStreamer::testTrajectory(const ServoConfig& config) {
  const Nanos step = config.period;
  const auto n = static_cast<std::size_t>(std::ceil(config.test_duration_s / toSeconds(step))) + 1;
  std::vector<JointVector> samples(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = toSeconds(static_cast<Nanos>(k) * step);
    const double offset = config.test_amplitude * 0.5 *
                          (1.0 - std::cos(2.0 * std::numbers::pi * t / config.test_period_s));
    for (std::size_t i = 0; i < config.joint_count; ++i) samples[k][i] = offset;
  }
  return JointTrajectoryStreamer(std::move(samples), step, config.joint_count);
}

JointVector JointTrajectoryStreamer::plannedAt(Nanos t) const noexcept {
  JointVector q = start_;
  const Nanos clamped = std::clamp<Nanos>(t, 0, duration());
  const auto k = static_cast<std::size_t>(clamped / step_);
  const double frac =
      static_cast<double>(clamped - static_cast<Nanos>(k) * step_) / static_cast<double>(step_);
  const JointVector& a = samples_[k];
  const JointVector& b = samples_[std::min(k + 1, samples_.size() - 1)];
  for (std::size_t i = 0; i < joints_; ++i) q[i] += a[i] + frac * (b[i] - a[i]);
  return q;
}

bool JointTrajectoryStreamer::sample(Nanos t, JointVector& q) noexcept {
  q = plannedAt(t);
  return true;
}

}  // namespace tt::servo
