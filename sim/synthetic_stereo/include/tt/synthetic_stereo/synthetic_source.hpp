// The synthetic stereo camera pair as a capture::FrameSource: triggers both
// cameras at the configured rate, renders the ball of the scheduled paths,
// and records the ground truth of every trigger for the evaluator.
#pragma once

#include <array>
#include <memory>
#include <random>
#include <vector>

#include "tt/capture/frame_source.hpp"
#include "tt/synthetic_stereo/stereo_renderer.hpp"

namespace tt::synthetic_stereo {

struct FrameTruth {
  std::uint64_t frame_id = 0;
  Nanos capture_time = 0;  ///< mid-exposure, the same stamp the frames carry (before jitter)
  double session_time_s = 0.0;
  bool ball_in_play = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< ball centre at mid-exposure
  std::array<CameraTruth, 2> cameras{};
  std::array<bool, 2> delivered{true, true};  ///< false when the frame was dropped
};

class SyntheticStereoSource final : public capture::FrameSource {
 public:
  /// Renders [0, duration_s) of the session; `paths` must not overlap in
  /// time (std::invalid_argument). With `realtime`, each frame is delivered
  /// when its exposure ends on the monotonic clock; otherwise as fast as
  /// possible with virtual timestamps starting at `clock_start`.
  SyntheticStereoSource(const camera::StereoRig& rig, const RenderSettings& settings,
                        std::vector<ScheduledPath> paths, double duration_s, bool realtime,
                        Nanos clock_start = 0);

  /// Fixes the session's origin on the monotonic clock before the first
  /// read: trigger k's exposure then starts at `epoch` + k / fps (in real
  /// time the first read waits for it) instead of at the first read. This is
  /// how the world clock's t = 0 becomes a known capture-clock instant.
  void startAt(Nanos epoch) noexcept {
    clock_start_ = epoch;
    epoch_fixed_ = true;
  }
  /// The capture-clock instant of session time 0 (valid once fixed or read).
  [[nodiscard]] Nanos epoch() const noexcept { return clock_start_; }

  capture::ReadStatus read(capture::Frame& out) noexcept override;
  [[nodiscard]] const std::string& lastError() const noexcept override { return error_; }
  [[nodiscard]] std::string description() const override;

  /// Truth of every trigger so far, indexed by frame id.
  [[nodiscard]] const std::vector<FrameTruth>& truth() const noexcept { return truth_; }
  /// Total time spent rendering (both cameras) and the number of triggers.
  [[nodiscard]] Nanos renderTime() const noexcept { return render_time_; }
  [[nodiscard]] std::uint64_t triggers() const noexcept { return next_trigger_; }
  [[nodiscard]] std::uint64_t frameCount() const noexcept { return frame_count_; }
  [[nodiscard]] StereoRenderer& renderer() noexcept { return *renderer_; }
  /// Real time only: triggers lost because the reader fell more than
  /// kDriverBuffers frames behind (both images lost, truth kept).
  [[nodiscard]] std::uint64_t overruns() const noexcept { return overruns_; }
  static constexpr std::uint64_t kDriverBuffers = 2;

 private:
  [[nodiscard]] const ScheduledPath* pathAt(double t) const noexcept;

  std::unique_ptr<StereoRenderer> renderer_;
  RenderSettings settings_;
  std::vector<ScheduledPath> paths_;
  bool realtime_;
  Nanos clock_start_;
  bool epoch_fixed_ = false;
  std::uint64_t frame_count_;
  std::uint64_t next_trigger_ = 0;
  int next_side_ = 0;  // 0 left, 1 right, of trigger next_trigger_ - 1
  std::vector<FrameTruth> truth_;
  Nanos render_time_ = 0;
  std::uint64_t overruns_ = 0;
  std::mt19937_64 rng_;
  std::string error_;
};

}  // namespace tt::synthetic_stereo
