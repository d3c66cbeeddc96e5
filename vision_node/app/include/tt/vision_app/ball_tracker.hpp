// Predicts where the ball will be in each image, so the detector searches a
// small region of interest instead of the full frame. Ballistic prediction
// (constant velocity from the last two 3D points plus gravity); no track, or a
// gap longer than `max_gap`, means "acquire": no hint, full-frame search.
#pragma once

#include <Eigen/Core>
#include <array>

#include "tt/camera/stereo_rig.hpp"
#include "tt/core/time.hpp"
#include "tt/detection/detector.hpp"

namespace tt::vision_app {

struct TrackerSettings {
  /// ROI search radius (px) with a two-point (velocity) prediction.
  double search_radius_px = 24.0;
  /// ...and with only one previous point (velocity unknown).
  double search_radius_first_px = 60.0;
  /// Without an observation for this long, search full frames again.
  Nanos max_gap = fromMillis(40.0);
  double gravity = 9.802;
  double ball_radius_m = 0.02;
};

class BallTracker {
 public:
  BallTracker(const camera::StereoRig& rig, const TrackerSettings& settings) noexcept;

  /// Fills one hint per camera for a pair captured at `t`; returns false (no
  /// hints: acquire) when there is no recent track. A camera whose predicted
  /// position falls outside its image gets `has_hint[side] = false`.
  bool predict(Nanos t, std::array<detection::RoiHint, 2>& hints,
               std::array<bool, 2>& has_hint) const noexcept;
  /// Adds an accepted 3D observation.
  void update(Nanos t, const Eigen::Vector3d& position) noexcept;
  void reset() noexcept { count_ = 0; }

 private:
  const camera::StereoRig* rig_;
  TrackerSettings settings_;
  std::array<Eigen::Vector3d, 2> points_{};  // [0] older, [1] newest
  std::array<Nanos, 2> times_{0, 0};
  int count_ = 0;
};

}  // namespace tt::vision_app
