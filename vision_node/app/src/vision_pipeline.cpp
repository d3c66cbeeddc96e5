#include "tt/vision_app/vision_pipeline.hpp"

#include <cmath>

namespace tt::vision_app {

VisionPipeline::VisionPipeline(const camera::StereoRig& rig,
                               const detection::DetectorConfig& detector,
                               const stereo::StereoConfig& stereo, const TrackerSettings& tracker)
    : rig_(rig),
      detectors_{detection::Detector(detector), detection::Detector(detector)},
      triangulator_(rig_, stereo),
      tracker_(rig_, tracker) {}

bool VisionPipeline::process(const capture::StereoPair& pair, wire::Observation& observation,
                             PairTiming& timing) noexcept {
  const Nanos start = monotonicNow();
  ++counts_.pairs;
  std::array<detection::RoiHint, 2> hints{};
  std::array<bool, 2> has_hint{false, false};
  tracker_.predict(pair.capture_time, hints, has_hint);
  timing.used_roi = has_hint[0] && has_hint[1];

  std::array<bool, 2> found{false, false};
  const std::array<const cv::Mat*, 2> images{&pair.left.image, &pair.right.image};
  for (std::size_t s = 0; s < 2; ++s) {
    const Nanos t0 = monotonicNow();
    const detection::Status status =
        detectors_[s].detect(*images[s], has_hint[s] ? &hints[s] : nullptr, detections_[s]);
    (s == 0 ? timing.detect_left : timing.detect_right) = monotonicNow() - t0;
    ++(has_hint[s] ? counts_.roi_searches : counts_.full_frame_searches);
    found[s] = status == detection::Status::kOk;
    counts_.detected[s] += found[s] ? 1 : 0;
  }
  timing.triangulate = 0;
  bool ok = false;
  if (found[0] && found[1]) {
    ++counts_.both_detected;
    const Nanos t0 = monotonicNow();
    const detection::Detection& l = detections_[0];
    const detection::Detection& r = detections_[1];
    const stereo::StereoStatus status =
        triangulator_.triangulate({l.u, l.v}, l.covariance, {r.u, r.v}, r.covariance, point_);
    timing.triangulate = monotonicNow() - t0;
    ++counts_.stereo_status[static_cast<std::size_t>(status)];
    if (status == stereo::StereoStatus::kOk) {
      ok = true;
      observation.sequence = ++sequence_;
      observation.capture_time = pair.capture_time;
      for (int i = 0; i < 3; ++i) {
        observation.position_m[static_cast<std::size_t>(i)] = point_.position[i];
      }
      observation.num_centres = 2;
      observation.centres[0] = wire::ImageCentre{0, l.u, l.v};
      observation.centres[1] = wire::ImageCentre{1, r.u, r.v};
      observation.position_sigma_m = std::sqrt(std::max(0.0, point_.covariance.trace() / 3.0));
      observation.reprojection_error_px = point_.reprojection_rms_px;
      tracker_.update(pair.capture_time, point_.position);
      ++counts_.observations;
    }
  }
  timing.total = monotonicNow() - start;
  return ok;
}

}  // namespace tt::vision_app
