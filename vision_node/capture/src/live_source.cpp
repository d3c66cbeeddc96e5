#include "tt/capture/live_source.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <opencv2/videoio.hpp>

namespace tt::capture {
namespace {

std::unique_ptr<cv::VideoCapture> openCamera(const char* name, const std::string& device,
                                             const LiveCameraSettings& s) {
  if (!std::filesystem::exists(device)) {
    throw SourceError(
        fmt::format("{} camera: device {} does not exist (no camera attached, or "
                    "wrong path in config/capture.yaml live.{}_device)",
                    name, device, name));
  }
  auto camera = std::make_unique<cv::VideoCapture>();
  bool opened = false;
  try {
    opened = camera->open(device, cv::CAP_V4L2);
  } catch (const cv::Exception& e) {
    throw SourceError(fmt::format("{} camera: opening {} failed: {}", name, device, e.what()));
  }
  if (!opened || !camera->isOpened()) {
    throw SourceError(fmt::format(
        "{} camera: cannot open {} with V4L2 (not a capture device, busy, or no permission)", name,
        device));
  }
  if (s.fourcc.size() == 4) {
    camera->set(cv::CAP_PROP_FOURCC,
                cv::VideoWriter::fourcc(s.fourcc[0], s.fourcc[1], s.fourcc[2], s.fourcc[3]));
  }
  camera->set(cv::CAP_PROP_FRAME_WIDTH, s.width);
  camera->set(cv::CAP_PROP_FRAME_HEIGHT, s.height);
  camera->set(cv::CAP_PROP_FPS, s.fps);
  camera->set(cv::CAP_PROP_BUFFERSIZE, 2);     // small queue: stale frames are worse than drops
  camera->set(cv::CAP_PROP_AUTO_EXPOSURE, 1);  // V4L2 "manual" mode
  if (s.exposure > 0.0) {
    camera->set(cv::CAP_PROP_EXPOSURE, s.exposure);
  }
  const int width = static_cast<int>(camera->get(cv::CAP_PROP_FRAME_WIDTH));
  const int height = static_cast<int>(camera->get(cv::CAP_PROP_FRAME_HEIGHT));
  if (width != s.width || height != s.height) {
    throw SourceError(fmt::format("{} camera {}: asked for {}x{}, the driver gives {}x{}", name,
                                  device, s.width, s.height, width, height));
  }
  return camera;
}

}  // namespace

LiveStereoSource::LiveStereoSource(const LiveCameraSettings& settings) : settings_(settings) {
  if (settings.left_device == settings.right_device) {
    throw SourceError(
        fmt::format("left and right camera are the same device {}", settings.left_device));
  }
  cameras_[0] = openCamera("left", settings.left_device, settings);
  cameras_[1] = openCamera("right", settings.right_device, settings);
}

LiveStereoSource::~LiveStereoSource() = default;

ReadStatus LiveStereoSource::read(Frame& out) noexcept {
  try {
    int side = 1;
    if (!right_pending_) {
      // Dequeue both buffers back to back, decode afterwards.
      for (int s = 0; s < 2; ++s) {
        if (!cameras_[s]->grab()) {
          error_ = fmt::format("{} camera stopped delivering frames",
                               s == 0 ? settings_.left_device : settings_.right_device);
          return ReadStatus::kError;
        }
        const double stamp_ms = cameras_[s]->get(cv::CAP_PROP_POS_MSEC);
        grab_time_[s] = stamp_ms > 0.0 ? fromMillis(stamp_ms) : monotonicNow();
      }
      side = 0;
    }
    if (!cameras_[side]->retrieve(out.image) || out.image.empty()) {
      error_ = fmt::format("cannot decode a frame of {}",
                           side == 0 ? settings_.left_device : settings_.right_device);
      return ReadStatus::kError;
    }
    out.side = side == 0 ? camera::Side::kLeft : camera::Side::kRight;
    out.frame_id = next_id_;
    out.capture_time = grab_time_[side] - settings_.timestamp_delay;
    right_pending_ = side == 0;
    if (side == 1) {
      ++next_id_;
    }
  } catch (const std::exception& e) {
    error_ = fmt::format("live capture failed: {}", e.what());
    return ReadStatus::kError;
  }
  return ReadStatus::kFrame;
}

std::string LiveStereoSource::description() const {
  return fmt::format("live V4L2 cameras {} + {} at {}x{} {} fps", settings_.left_device,
                     settings_.right_device, settings_.width, settings_.height, settings_.fps);
}

}  // namespace tt::capture
