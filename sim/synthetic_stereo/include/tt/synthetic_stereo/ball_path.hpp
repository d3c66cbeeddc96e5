// A sampled ball trajectory (time, position), e.g. from tt_ball's
// sampleTrajectory, queried at any time by linear interpolation. Sample it
// finely (1 kHz or more): over 1 ms the interpolation error of a ball in
// flight is below a micrometre, and a bounce stays a sharp corner.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace tt::synthetic_stereo {

struct PathSample {
  double t = 0.0;                                      ///< s, on the path's own time axis
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< ball centre, world, m
};

class BallPath {
 public:
  /// Throws std::invalid_argument for fewer than 2 samples, non-finite values
  /// or times that do not strictly increase.
  explicit BallPath(std::vector<PathSample> samples);

  [[nodiscard]] double startTime() const noexcept { return samples_.front().t; }
  [[nodiscard]] double endTime() const noexcept { return samples_.back().t; }
  /// False (and `position` untouched) outside [startTime, endTime].
  bool positionAt(double t, Eigen::Vector3d& position) const noexcept;
  [[nodiscard]] const std::vector<PathSample>& samples() const noexcept { return samples_; }

 private:
  std::vector<PathSample> samples_;
};

/// A path placed on the session's time axis: the ball is in play from
/// `start_s` for the path's duration (its own time axis shifted so that its
/// first sample is at start_s).
struct ScheduledPath {
  double start_s = 0.0;
  BallPath path;
};

}  // namespace tt::synthetic_stereo
