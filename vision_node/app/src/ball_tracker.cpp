#include "tt/vision_app/ball_tracker.hpp"

namespace tt::vision_app {

BallTracker::BallTracker(const camera::StereoRig& rig, const TrackerSettings& settings) noexcept
    : rig_(&rig), settings_(settings) {}

bool BallTracker::predict(Nanos t, std::array<detection::RoiHint, 2>& hints,
                          std::array<bool, 2>& has_hint) const noexcept {
  has_hint = {false, false};
  if (count_ == 0 || t - times_[1] > settings_.max_gap) {
    return false;
  }
  const double dt = toSeconds(t - times_[1]);
  Eigen::Vector3d predicted = points_[1];
  double radius = settings_.search_radius_first_px;
  if (count_ >= 2 && times_[1] > times_[0]) {
    const Eigen::Vector3d velocity = (points_[1] - points_[0]) / toSeconds(times_[1] - times_[0]);
    predicted += velocity * dt;
    predicted.z() -= 0.5 * settings_.gravity * dt * dt;
    radius = settings_.search_radius_px;
  }
  for (int s = 0; s < 2; ++s) {
    const camera::CameraModel& cam = rig_->camera(static_cast<camera::Side>(s));
    Eigen::Vector2d px;
    if (!cam.project(predicted, px) || !cam.isInside(px, -radius)) {
      continue;
    }
    const double depth = (cam.worldToCamera() * predicted).z();
    detection::RoiHint& hint = hints[static_cast<std::size_t>(s)];
    hint.u = px.x();
    hint.v = px.y();
    hint.search_radius_px = radius;
    hint.expected_radius_px = cam.intrinsics().fx * settings_.ball_radius_m / depth;
    has_hint[static_cast<std::size_t>(s)] = true;
  }
  return has_hint[0] || has_hint[1];
}

void BallTracker::update(Nanos t, const Eigen::Vector3d& position) noexcept {
  if (count_ > 0 && t - times_[1] > settings_.max_gap) {
    count_ = 0;  // a new flight: the old velocity means nothing
  }
  points_[0] = points_[1];
  times_[0] = times_[1];
  points_[1] = position;
  times_[1] = t;
  count_ = count_ < 2 ? count_ + 1 : 2;
}

}  // namespace tt::vision_app
