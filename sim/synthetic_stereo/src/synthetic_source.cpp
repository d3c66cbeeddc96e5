#include "tt/synthetic_stereo/synthetic_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tt::synthetic_stereo {

SyntheticStereoSource::SyntheticStereoSource(const camera::StereoRig& rig,
                                             const RenderSettings& settings,
                                             std::vector<ScheduledPath> paths, double duration_s,
                                             bool realtime, Nanos clock_start)
    : renderer_(std::make_unique<StereoRenderer>(rig, settings)),
      settings_(settings),
      paths_(std::move(paths)),
      realtime_(realtime),
      clock_start_(clock_start),
      frame_count_(
          static_cast<std::uint64_t>(std::max(0.0, std::floor(duration_s * settings.fps)))),
      rng_(settings.seed ^ 0x5eedULL) {
  std::sort(paths_.begin(), paths_.end(),
            [](const ScheduledPath& a, const ScheduledPath& b) { return a.start_s < b.start_s; });
  for (std::size_t i = 1; i < paths_.size(); ++i) {
    const double previous_end =
        paths_[i - 1].start_s + paths_[i - 1].path.endTime() - paths_[i - 1].path.startTime();
    if (paths_[i].start_s < previous_end) {
      throw std::invalid_argument(fmt::format(
          "ball paths overlap: path starting at {} s begins before the previous ends at {} s",
          paths_[i].start_s, previous_end));
    }
  }
  truth_.reserve(frame_count_);
}

const ScheduledPath* SyntheticStereoSource::pathAt(double t) const noexcept {
  for (const ScheduledPath& p : paths_) {
    if (t >= p.start_s && t <= p.start_s + p.path.endTime() - p.path.startTime()) {
      return &p;
    }
  }
  return nullptr;
}

capture::ReadStatus SyntheticStereoSource::read(capture::Frame& out) noexcept {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (;;) {
    if (next_side_ == 0) {
      if (next_trigger_ >= frame_count_) {
        return capture::ReadStatus::kEndOfStream;
      }
      if (next_trigger_ == 0 && realtime_ && !epoch_fixed_) {
        clock_start_ = monotonicNow();
      }
      if (realtime_ && next_trigger_ > 0) {
        // A real camera does not wait for a slow reader: its driver queue
        // (kDriverBuffers frames) overflows and the oldest frames are lost.
        const double period = 1.0 / settings_.fps;
        const double elapsed = toSeconds(monotonicNow() - clock_start_) - settings_.exposure_s;
        const auto newest = static_cast<std::uint64_t>(std::max(0.0, std::floor(elapsed / period)));
        while (next_trigger_ + kDriverBuffers <= newest && next_trigger_ < frame_count_) {
          FrameTruth lost;
          lost.frame_id = next_trigger_;
          lost.session_time_s =
              static_cast<double>(next_trigger_) * period + 0.5 * settings_.exposure_s;
          lost.capture_time = clock_start_ + fromSeconds(lost.session_time_s);
          lost.delivered = {false, false};
          truth_.push_back(lost);
          ++next_trigger_;
          ++overruns_;
        }
        if (next_trigger_ >= frame_count_) {
          return capture::ReadStatus::kEndOfStream;
        }
      }
      FrameTruth truth;
      truth.frame_id = next_trigger_;
      const double start = static_cast<double>(next_trigger_) / settings_.fps;
      truth.session_time_s = start + 0.5 * settings_.exposure_s;
      truth.capture_time = clock_start_ + fromSeconds(truth.session_time_s);
      const ScheduledPath* path = pathAt(truth.session_time_s);
      if (path != nullptr) {
        truth.ball_in_play = path->path.positionAt(
            truth.session_time_s - path->start_s + path->path.startTime(), truth.position);
      }
      for (int s = 0; s < 2; ++s) {
        truth.delivered[static_cast<std::size_t>(s)] =
            !(settings_.drop_probability > 0.0 && unit(rng_) < settings_.drop_probability);
      }
      truth_.push_back(truth);
      ++next_trigger_;
      if (realtime_) {
        // A real frame exists only once its exposure has ended.
        sleepUntil(clock_start_ + fromSeconds(start + settings_.exposure_s));
      }
    }
    FrameTruth& truth = truth_.back();
    const int side = next_side_;
    next_side_ = 1 - next_side_;
    const double start = truth.session_time_s - 0.5 * settings_.exposure_s;
    const ScheduledPath* path = pathAt(truth.session_time_s);
    const Nanos t0 = monotonicNow();
    renderer_->render(side == 0 ? camera::Side::kLeft : camera::Side::kRight, path, start,
                      out.image, truth.cameras[static_cast<std::size_t>(side)]);
    render_time_ += monotonicNow() - t0;
    if (!truth.delivered[static_cast<std::size_t>(side)]) {
      continue;  // rendered for the truth record, then lost on the "bus"
    }
    out.side = side == 0 ? camera::Side::kLeft : camera::Side::kRight;
    out.frame_id = truth.frame_id;
    out.capture_time = truth.capture_time;
    if (settings_.timestamp_jitter_s > 0.0) {
      out.capture_time += fromSeconds((2.0 * unit(rng_) - 1.0) * settings_.timestamp_jitter_s);
    }
    return capture::ReadStatus::kFrame;
  }
}

std::string SyntheticStereoSource::description() const {
  return fmt::format("synthetic stereo ({} frames at {} fps, {} ball paths, {})", frame_count_,
                     settings_.fps, paths_.size(), realtime_ ? "real time" : "as fast as possible");
}

}  // namespace tt::synthetic_stereo
