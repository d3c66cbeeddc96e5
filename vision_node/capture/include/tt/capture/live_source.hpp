// Two live cameras through OpenCV's V4L2 backend.
//
// Synchronisation is the cameras' job: both must run in external-trigger
// mode, wired to one 125 Hz trigger (see docs/vision.md). This source grabs
// both cameras back to back (grab() then retrieve(), so the two dequeues are
// microseconds apart), takes each frame's V4L2 buffer timestamp
// (CLOCK_MONOTONIC, via CAP_PROP_POS_MSEC) when the driver provides one and
// the host clock at grab otherwise, and subtracts the configured delay from
// mid-exposure to that timestamp. Pairing by timestamp is then robust to a
// camera dropping a frame; pairing by frame id is only right when neither
// camera ever drops one.
#pragma once

#include <memory>
#include <string>

#include "tt/capture/frame_source.hpp"

namespace cv {
class VideoCapture;
}

namespace tt::capture {

struct LiveCameraSettings {
  std::string left_device = "/dev/video0";
  std::string right_device = "/dev/video1";
  int width = 640;
  int height = 480;
  double fps = 125.0;
  /// Four-character pixel format asked of the driver ("" keeps the default).
  std::string fourcc = "YUYV";
  /// Manual exposure in V4L2 units (100 us for most UVC cameras); <= 0 keeps
  /// the camera's setting. Auto exposure is always switched off.
  double exposure = 20.0;
  /// Delay from the middle of the exposure to the buffer timestamp.
  Nanos timestamp_delay = fromMillis(1.0);
};

class LiveStereoSource final : public FrameSource {
 public:
  /// Opens both devices; throws SourceError naming the device when one is
  /// absent, busy, or refuses the requested size.
  explicit LiveStereoSource(const LiveCameraSettings& settings);
  ~LiveStereoSource() override;

  ReadStatus read(Frame& out) noexcept override;
  [[nodiscard]] const std::string& lastError() const noexcept override { return error_; }
  [[nodiscard]] std::string description() const override;

 private:
  LiveCameraSettings settings_;
  std::unique_ptr<cv::VideoCapture> cameras_[2];
  std::uint64_t next_id_ = 0;
  bool right_pending_ = false;  // the right frame of the last grab is not yet retrieved
  Nanos grab_time_[2] = {0, 0};
  std::string error_;
};

}  // namespace tt::capture
