// Builds the frame source an AppOptions asks for. The synthetic source exists
// only where sim/ is built (TT_HAVE_SYNTHETIC_STEREO).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "tt/camera/stereo_rig.hpp"
#include "tt/capture/frame_source.hpp"
#include "tt/vision_app/app.hpp"

namespace tt::vision_app {

struct ObservedFrame {
  std::uint64_t frame_id = 0;
  Nanos capture_time = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct SourceBundle {
  std::unique_ptr<capture::FrameSource> source;
  /// Scores observations against truth, when the source has any.
  std::function<std::optional<Accuracy>(const std::vector<ObservedFrame>&)> evaluate;
  /// Render time of the last pair's two images (synthetic only), ns.
  std::function<Nanos()> render_time_total;
  /// Triggers the source lost because the reader fell behind (synthetic, real time).
  std::function<std::uint64_t()> overruns;
  /// Called once at the end (e.g. to save the truth next to a recording).
  std::function<void()> finish;
  /// World source: fixes world t = 0 on the capture clock just before the
  /// first read (after the rest of start-up) and returns that instant.
  std::function<Nanos()> start_world_clock;
  /// Where the world epoch goes (world source).
  std::string world_epoch_file;
  /// World source: each serve's index and the world-time window its ball is
  /// drawn in, for the per-serve observation counts.
  std::vector<ServeWindow> serve_windows;
  /// Appended to the source's description in the report.
  std::string note;
};

SourceBundle makeSource(const AppOptions& options, const camera::StereoRig& rig);

}  // namespace tt::vision_app
