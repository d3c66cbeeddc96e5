#include "tt/kinematics/comfort.hpp"

namespace tt::kinematics {

double comfortCost(const ArmModel& model, const JointVector& q) noexcept {
  const JointVector range = model.limits().upper - model.limits().lower;
  return ((q - model.ready()).array() / range.array()).square().sum();
}

JointVector comfortGradient(const ArmModel& model, const JointVector& q) noexcept {
  const JointVector range = model.limits().upper - model.limits().lower;
  return (2.0 * (q - model.ready()).array() / range.array().square()).matrix();
}

JointVector limitBarrierGradient(const ArmModel& model, const JointVector& q,
                                 double margin_fraction) noexcept {
  JointVector grad = JointVector::Zero();
  for (int i = 0; i < kJointCount; ++i) {
    const double lo = model.limits().lower(i);
    const double hi = model.limits().upper(i);
    const double margin = margin_fraction * (hi - lo);
    if (margin <= 0.0) {
      continue;
    }
    if (q(i) > hi - margin) {
      grad(i) = 2.0 * (q(i) - (hi - margin)) / (margin * margin);
    } else if (q(i) < lo + margin) {
      grad(i) = 2.0 * (q(i) - (lo + margin)) / (margin * margin);
    }
  }
  return grad;
}

}  // namespace tt::kinematics
