// Per stereo pair: ROI prediction -> detection in both images (full frame to
// acquire) -> epipolar check and triangulation -> a wire::Observation.
// Preallocated; process() never allocates, logs or throws.
#pragma once

#include <array>
#include <cstdint>

#include "tt/capture/pair_assembler.hpp"
#include "tt/detection/detector.hpp"
#include "tt/stereo/triangulator.hpp"
#include "tt/vision_app/ball_tracker.hpp"
#include "tt/wire/observation.hpp"

namespace tt::vision_app {

struct PipelineCounts {
  std::uint64_t pairs = 0;
  std::uint64_t roi_searches = 0;         ///< images searched from a prediction
  std::uint64_t full_frame_searches = 0;  ///< images searched whole (acquisition)
  std::array<std::uint64_t, 2> detected{0, 0};
  std::uint64_t both_detected = 0;
  std::array<std::uint64_t, 6> stereo_status{};  ///< by tt::stereo::StereoStatus
  std::uint64_t observations = 0;
};

/// Timing of one pair, nanoseconds.
struct PairTiming {
  Nanos detect_left = 0;
  Nanos detect_right = 0;
  Nanos triangulate = 0;
  Nanos total = 0;
  bool used_roi = false;  ///< both images were searched from a prediction
};

class VisionPipeline {
 public:
  VisionPipeline(const camera::StereoRig& rig, const detection::DetectorConfig& detector,
                 const stereo::StereoConfig& stereo, const TrackerSettings& tracker);

  /// Returns true and fills `observation` when the pair yields a ball.
  bool process(const capture::StereoPair& pair, wire::Observation& observation,
               PairTiming& timing) noexcept;

  [[nodiscard]] const PipelineCounts& counts() const noexcept { return counts_; }
  [[nodiscard]] const std::array<detection::Detection, 2>& lastDetections() const noexcept {
    return detections_;
  }
  [[nodiscard]] const stereo::StereoPoint& lastPoint() const noexcept { return point_; }
  [[nodiscard]] const camera::StereoRig& rig() const noexcept { return rig_; }

 private:
  camera::StereoRig rig_;
  std::array<detection::Detector, 2> detectors_;
  stereo::Triangulator triangulator_;
  BallTracker tracker_;
  std::array<detection::Detection, 2> detections_{};
  stereo::StereoPoint point_{};
  PipelineCounts counts_{};
  std::uint64_t sequence_ = 0;
};

}  // namespace tt::vision_app
