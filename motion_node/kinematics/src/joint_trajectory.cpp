#include "tt/kinematics/joint_trajectory.hpp"

#include <cmath>

namespace tt::kinematics {

JointTrajectory::JointTrajectory(std::size_t capacity)
    : positions_(capacity, JointVector::Zero()), velocities_(capacity, JointVector::Zero()) {}

void JointTrajectory::reset(double start, double period) noexcept {
  size_ = 0;
  start_ = start;
  period_ = period;
  strike_index = 0;
  follow_through_end = 0;
}

bool JointTrajectory::push(const JointVector& q, const JointVector& qd) noexcept {
  if (size_ >= positions_.size()) {
    return false;
  }
  positions_[size_] = q;
  velocities_[size_] = qd;
  ++size_;
  return true;
}

double JointTrajectory::endTime() const noexcept {
  return size_ == 0 ? start_ : time(size_ - 1);
}

void JointTrajectory::reference(double t, JointVector& q, JointVector& qd) const noexcept {
  if (size_ == 0) {
    q.setZero();
    qd.setZero();
    return;
  }
  const double s = (t - start_) / period_;
  if (!(s > 0.0)) {  // also catches NaN
    q = positions_[0];
    qd = velocities_[0];
    return;
  }
  if (s >= static_cast<double>(size_ - 1)) {  // also +inf; checked before the cast
    q = positions_[size_ - 1];
    qd.setZero();  // the plan ends at rest
    return;
  }
  const auto i = static_cast<std::size_t>(std::floor(s));
  const double f = s - static_cast<double>(i);
  q = (1.0 - f) * positions_[i] + f * positions_[i + 1];
  qd = velocities_[i];
}

}  // namespace tt::kinematics
