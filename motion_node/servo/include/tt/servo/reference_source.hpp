// Where the servo loop's joint references come from. The motion pipeline
// (planner + IK) will implement this; for now a joint trajectory streamer
// plays a sampled joint trajectory.
#pragma once

#include <cstddef>
#include <vector>

#include "tt/servo/servo_config.hpp"

namespace tt::servo {

class ReferenceSource {
 public:
  virtual ~ReferenceSource() = default;
  /// Called once when the drives are enabled, with their actual positions
  /// (so a plan can start where the arm is).
  virtual void begin(const JointVector& start) noexcept = 0;
  /// Planned joint positions `t` ns after begin(); called from the servo
  /// cycle: must not allocate, block or throw. Return false when there is
  /// no plan for `t` (the loop then holds the last reference).
  virtual bool sample(Nanos t, JointVector& q) noexcept = 0;
};

/// A joint trajectory sampled at a fixed step, played with linear
/// interpolation between samples and held at its last sample. Samples are
/// offsets added to the start position given to begin().
class JointTrajectoryStreamer final : public ReferenceSource {
 public:
  /// `samples[k]` is the offset at k * step. Throws std::invalid_argument if
  /// empty or step <= 0 (set-up time).
  JointTrajectoryStreamer(std::vector<JointVector> samples, Nanos step, std::size_t joints);

  /// The test trajectory of config/can.yaml: every joint moves
  /// amplitude * (1 - cos(2 pi t / period)) / 2, from rest, for `duration_s`.
  static JointTrajectoryStreamer testTrajectory(const ServoConfig& config);

  void begin(const JointVector& start) noexcept override { start_ = start; }
  bool sample(Nanos t, JointVector& q) noexcept override;

  /// The planned position at `t` (what sample() returns), for tests.
  [[nodiscard]] JointVector plannedAt(Nanos t) const noexcept;
  [[nodiscard]] Nanos duration() const noexcept {
    return static_cast<Nanos>(samples_.size() - 1) * step_;
  }

 private:
  std::vector<JointVector> samples_;
  Nanos step_;
  std::size_t joints_;
  JointVector start_{};
};

}  // namespace tt::servo
