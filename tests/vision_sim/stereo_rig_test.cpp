// config/cameras.yaml: the default rig covers what it must; the YAML writer
// and reader round-trip; bad files fail naming file and key.
#include "tt/camera/stereo_rig.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "tt/core/config.hpp"

namespace tt::camera {
namespace {

const std::string kDefaultRig = std::string(TT_CONFIG_DIR) + "/cameras.yaml";

TEST(StereoRigTest, DefaultRigCoversTableAndStrokePlane) {
  const StereoRig rig = loadStereoRig(kDefaultRig);
  EXPECT_NEAR(rig.baseline(), 1.8, 1e-9);
  std::vector<Eigen::Vector3d> must_see;
  for (double x : {-1.37, 1.37}) {
    for (double y : {-0.7625, 0.7625}) {
      must_see.emplace_back(x, y, 0.0);   // table corners
      must_see.emplace_back(x, y, 0.45);  // ball flight height above them
    }
  }
  for (double y : {-0.915, 0.915}) {
    must_see.emplace_back(0.0, y, 0.1525);  // net posts
  }
  for (double y : {-0.75, 0.75}) {
    for (double z : {0.0, 0.55}) {
      must_see.emplace_back(1.25, y, z);  // stroke plane window
    }
  }
  for (Side side : {Side::kLeft, Side::kRight}) {
    const CameraModel& camera = rig.camera(side);
    for (const auto& p : must_see) {
      Eigen::Vector2d pixel;
      ASSERT_TRUE(camera.project(p, pixel)) << sideName(side);
      EXPECT_TRUE(camera.isInside(pixel, 8.0))
          << sideName(side) << " does not see " << p.transpose() << " (pixel " << pixel.transpose()
          << ")";
    }
    // The ball is at least 2.5 px in radius at the far end line.
    const double far = (camera.worldToCamera() * Eigen::Vector3d(-1.37, 0.0, 0.0)).z();
    EXPECT_GT(0.02 * camera.intrinsics().fx / far, 2.5);
  }
}

TEST(StereoRigTest, YamlRoundTripIsExact) {
  const StereoRig rig = loadStereoRig(kDefaultRig);
  const std::string path = std::string(TT_BINARY_DIR) + "/stereo_rig_roundtrip.yaml";
  saveStereoRig(rig, path, "written by a test\nsecond line");
  const StereoRig back = loadStereoRig(path);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const CameraModel& a = rig.camera(side);
    const CameraModel& b = back.camera(side);
    EXPECT_EQ(a.width(), b.width());
    EXPECT_EQ(a.intrinsics().fx, b.intrinsics().fx);
    EXPECT_EQ(a.intrinsics().cy, b.intrinsics().cy);
    EXPECT_EQ(a.distortion().asArray(), b.distortion().asArray());
    EXPECT_LT((a.worldToCamera().matrix() - b.worldToCamera().matrix()).norm(), 1e-15);
  }
  std::remove(path.c_str());
}

std::string cameraYaml(const std::string& extra_left) {
  return "cameras:\n"
         "  left: {width: 640, height: 480, fx: 700, fy: 700, cx: 320, cy: 240,\n"
         "         distortion: [0, 0, 0, 0, 0]" +
         extra_left +
         "}\n"
         "  right: {width: 640, height: 480, fx: 700, fy: 700, cx: 320, cy: 240,\n"
         "          distortion: [0, 0, 0, 0, 0], position: [3, 1, 1], look_at: [0, 0, 0]}\n";
}

std::string errorOf(const std::string& yaml) {
  try {
    const auto root = config::Reader::fromString(yaml, "test.yaml");
    (void)readStereoRig(root);
    root.finish();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(StereoRigTest, BadFilesFailNamingTheKey) {
  EXPECT_EQ(errorOf(cameraYaml(", position: [3, -1, 1], look_at: [0, 0, 0]")), "");
  const std::string not_rotation =
      errorOf(cameraYaml(", rotation: [1, 0, 0, 0, 1, 0, 0, 0.5, 1], translation: [0, 0, 3]"));
  EXPECT_NE(not_rotation.find("rotation"), std::string::npos) << not_rotation;
  EXPECT_NE(not_rotation.find("test.yaml"), std::string::npos) << not_rotation;
  const std::string both = errorOf(cameraYaml(
      ", position: [3, -1, 1], look_at: [0, 0, 0], rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1],"
      " translation: [0, 0, 3]"));
  EXPECT_NE(both.find("exactly one"), std::string::npos) << both;
  const std::string neither = errorOf(cameraYaml(""));
  EXPECT_NE(neither.find("left"), std::string::npos) << neither;
  const std::string degenerate = errorOf(cameraYaml(", position: [0, 0, 0], look_at: [0, 0, 0]"));
  EXPECT_NE(degenerate.find("look_at"), std::string::npos) << degenerate;
  const std::string unknown =
      errorOf(cameraYaml(", position: [3, -1, 1], look_at: [0, 0, 0], fz: 3"));
  EXPECT_NE(unknown.find("fz"), std::string::npos) << unknown;
  const std::string short_dist = errorOf(
      "cameras:\n  left: {width: 640, height: 480, fx: 700, fy: 700, cx: 320, cy: 240, "
      "distortion: [0, 0], position: [3, -1, 1], look_at: [0, 0, 0]}\n");
  EXPECT_NE(short_dist.find("distortion"), std::string::npos) << short_dist;
  EXPECT_THROW(loadStereoRig("/nonexistent/cameras.yaml"), config::ConfigError);
}

}  // namespace
}  // namespace tt::camera
