#include "tt/capture/capture_config.hpp"

#include "tt/core/config.hpp"

namespace tt::capture {

CaptureConfig readCaptureConfig(const config::Reader& root) {
  CaptureConfig out;
  const config::Reader pairing = root.child("pairing");
  out.pairing.mode = pairing.getEnum("mode", {"timestamp", "frame_id"}) == "frame_id"
                         ? PairingMode::kFrameId
                         : PairingMode::kTimestamp;
  out.pairing.tolerance = fromMillis(pairing.get<double>("tolerance_ms", 0.0, 4.0));
  out.pairing.max_pending = static_cast<std::size_t>(pairing.get<int>("max_pending", 1, 64));

  const config::Reader live = root.child("live");
  out.live.left_device = live.get<std::string>("left_device");
  out.live.right_device = live.get<std::string>("right_device");
  if (out.live.left_device == out.live.right_device) {
    live.fail("right_device", "must differ from left_device");
  }
  out.live.width = live.get<int>("width", 16, 8192);
  out.live.height = live.get<int>("height", 16, 8192);
  out.live.fps = live.get<double>("fps", 1.0, 1000.0);
  out.live.fourcc = live.get<std::string>("fourcc");
  if (!out.live.fourcc.empty() && out.live.fourcc.size() != 4) {
    live.fail("fourcc", "must be empty or four characters (e.g. YUYV, MJPG)");
  }
  out.live.exposure = live.get<double>("exposure", -1.0, 1e6);
  out.live.timestamp_delay = fromMillis(live.get<double>("timestamp_delay_ms", -100.0, 100.0));
  return out;
}

CaptureConfig loadCaptureConfig(const std::string& path) {
  const config::Reader root = config::Reader::loadFile(path);
  CaptureConfig out = readCaptureConfig(root);
  root.finish();
  return out;
}

}  // namespace tt::capture
