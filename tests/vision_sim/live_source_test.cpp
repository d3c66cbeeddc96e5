// Live cameras cannot be exercised here; what can: an absent or unusable
// device fails at start-up with an error naming it, and config checks.
#include "tt/capture/live_source.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tt/capture/capture_config.hpp"
#include "tt/core/config.hpp"

namespace tt::capture {
namespace {

std::string openError(const LiveCameraSettings& settings) {
  try {
    LiveStereoSource source(settings);
  } catch (const SourceError& e) {
    return e.what();
  }
  return {};
}

TEST(LiveSourceTest, AbsentDeviceFailsClearly) {
  LiveCameraSettings s;
  s.left_device = "/dev/video_tt_absent_0";
  s.right_device = "/dev/video_tt_absent_1";
  const std::string error = openError(s);
  EXPECT_NE(error.find("/dev/video_tt_absent_0"), std::string::npos) << error;
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
}

TEST(LiveSourceTest, NonCameraDeviceFailsClearly) {
  const std::string fake = std::string(TT_BINARY_DIR) + "/not_a_camera";
  std::ofstream(fake) << "x";
  LiveCameraSettings s;
  s.left_device = fake;
  s.right_device = "/dev/video_tt_absent_1";
  const std::string error = openError(s);
  EXPECT_NE(error.find(fake), std::string::npos) << error;
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
  std::filesystem::remove(fake);
}

TEST(LiveSourceTest, SameDeviceTwiceIsRejected) {
  LiveCameraSettings s;
  s.left_device = "/dev/video0";
  s.right_device = "/dev/video0";
  EXPECT_NE(openError(s).find("same device"), std::string::npos);
}

TEST(CaptureConfigTest, DefaultFileLoads) {
  const CaptureConfig c = loadCaptureConfig(std::string(TT_CONFIG_DIR) + "/capture.yaml");
  EXPECT_EQ(c.pairing.mode, PairingMode::kTimestamp);
  EXPECT_EQ(c.pairing.tolerance, fromMillis(1.0));
  EXPECT_EQ(c.live.width, 640);
  EXPECT_EQ(c.live.fps, 125.0);
}

TEST(CaptureConfigTest, BadValuesNameTheKey) {
  const std::string base =
      "live: {left_device: /dev/video0, right_device: /dev/video1, width: 640, height: 480,"
      " fps: 125, fourcc: YUYV, exposure: 20, timestamp_delay_ms: 1}\n";
  const auto error = [](const std::string& yaml) -> std::string {
    try {
      const auto root = config::Reader::fromString(yaml, "capture.yaml");
      (void)readCaptureConfig(root);
      root.finish();
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return {};
  };
  EXPECT_EQ(error("pairing: {mode: timestamp, tolerance_ms: 1, max_pending: 4}\n" + base), "");
  EXPECT_NE(error("pairing: {mode: timestamp, tolerance_ms: 9, max_pending: 4}\n" + base)
                .find("tolerance_ms"),
            std::string::npos);
  EXPECT_NE(
      error("pairing: {mode: nearest, tolerance_ms: 1, max_pending: 4}\n" + base).find("mode"),
      std::string::npos);
  EXPECT_NE(error("pairing: {mode: frame_id, tolerance_ms: 1, max_pending: 0}\n" + base)
                .find("max_pending"),
            std::string::npos);
}

}  // namespace
}  // namespace tt::capture
