// Joint references on the servo grid, in a buffer allocated once up front.
#pragma once

#include <cstddef>
#include <vector>

#include "tt/kinematics/types.hpp"

namespace tt::kinematics {

class JointTrajectory {
 public:
  /// Allocates room for `capacity` samples (start-up time, not the hot path).
  explicit JointTrajectory(std::size_t capacity = 1024);

  /// Empties the buffer and sets the time grid: sample i is at start + i * period.
  void reset(double start, double period) noexcept;
  /// Appends a sample; false (and nothing stored) when full.
  bool push(const JointVector& q, const JointVector& qd) noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return positions_.size(); }
  [[nodiscard]] double start() const noexcept { return start_; }
  [[nodiscard]] double period() const noexcept { return period_; }
  [[nodiscard]] double time(std::size_t i) const noexcept {
    return start_ + static_cast<double>(i) * period_;
  }
  [[nodiscard]] double endTime() const noexcept;
  [[nodiscard]] const JointVector& position(std::size_t i) const noexcept { return positions_[i]; }
  [[nodiscard]] const JointVector& velocity(std::size_t i) const noexcept { return velocities_[i]; }

  /// The per-cycle reference at time t: positions interpolated linearly between
  /// samples, velocity of the sample below; held at the first/last sample
  /// outside the plan. No allocation, no throw.
  void reference(double t, JointVector& q, JointVector& qd) const noexcept;

  /// Phase boundaries (sample indices): the stroke sample (t = T) and the end
  /// of the follow-through; the return to ready fills the rest.
  std::size_t strike_index = 0;
  std::size_t follow_through_end = 0;

 private:
  std::vector<JointVector> positions_;
  std::vector<JointVector> velocities_;
  std::size_t size_ = 0;
  double start_ = 0.0;
  double period_ = 0.003;
};

}  // namespace tt::kinematics
