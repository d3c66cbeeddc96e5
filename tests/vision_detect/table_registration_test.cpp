#include "tt/calibration/table_registration.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tt/camera/stereo_rig.hpp"

namespace tt::calibration {
namespace {

// The default rig re-expressed in its left camera's frame (what the stereo
// calibration produces), then registered from the table corners and the
// two net-post tops: the world extrinsics come back.
TEST(TableRegistration, RecoversTheWorldFrameFromTableCorners) {
  const camera::StereoRig truth =
      camera::loadStereoRig(std::string(TT_CONFIG_DIR) + "/cameras.yaml");
  const Eigen::Isometry3d world_to_left = truth.left.worldToCamera();
  const auto inLeftFrame = [&](const camera::CameraModel& c) {
    return camera::CameraModel(c.width(), c.height(), c.intrinsics(), c.distortion(),
                               c.worldToCamera() * world_to_left.inverse());
  };
  const camera::StereoRig calibrated{inLeftFrame(truth.left), inLeftFrame(truth.right)};

  std::vector<Eigen::Vector3d> world;
  for (const auto& c : tableCorners()) world.push_back(c);
  world.emplace_back(0.0, -0.7625 - 0.1525, 0.1525);  // net post tops
  world.emplace_back(0.0, 0.7625 + 0.1525, 0.1525);
  std::mt19937 rng(3);
  for (double noise : {0.0, 0.3}) {
    std::normal_distribution<double> n(0.0, noise > 0 ? noise : 1e-30);
    std::vector<RegistrationPoint> pts;
    for (const auto& w : world) {
      RegistrationPoint p{w, {}, {}};
      ASSERT_TRUE(truth.left.project(w, p.left_px));
      ASSERT_TRUE(truth.right.project(w, p.right_px));
      p.left_px += Eigen::Vector2d(n(rng), n(rng));
      p.right_px += Eigen::Vector2d(n(rng), n(rng));
      pts.push_back(p);
    }
    const TableRegistration reg = registerTable(calibrated, pts);
    const double tol = noise > 0 ? 1e-2 : 1e-7;  // 0.3 px is ~5 mm at the far corners
    EXPECT_LT((reg.rig.left.centreInWorld() - truth.left.centreInWorld()).norm(), 4 * tol);
    EXPECT_LT((reg.rig.right.centreInWorld() - truth.right.centreInWorld()).norm(), 4 * tol);
    EXPECT_LT(reg.rms_m, tol);
    EXPECT_NEAR(reg.scale, 1.0, noise > 0 ? 5e-3 : 1e-9);
    // A point in the middle of the court projects where the truth does.
    const Eigen::Vector3d probe(0.6, 0.2, 0.3);
    Eigen::Vector2d a, b;
    ASSERT_TRUE(reg.rig.right.project(probe, a) && truth.right.project(probe, b));
    EXPECT_LT((a - b).norm(), noise > 0 ? 1.0 : 1e-5);
  }
}

TEST(TableRegistration, RejectsTooFewOrCollinearPoints) {
  const camera::StereoRig rig = camera::loadStereoRig(std::string(TT_CONFIG_DIR) + "/cameras.yaml");
  std::vector<RegistrationPoint> pts;
  for (double x : {-1.0, 0.0, 1.0}) {
    RegistrationPoint p{{x, 0.0, 0.0}, {}, {}};
    ASSERT_TRUE(rig.left.project(p.world, p.left_px) && rig.right.project(p.world, p.right_px));
    pts.push_back(p);
  }
  EXPECT_THROW(registerTable(rig, {pts[0], pts[1]}), std::invalid_argument);
  EXPECT_THROW(registerTable(rig, pts), std::invalid_argument);
  // A point whose two pixels do not match names its index.
  pts[1].world = {0.0, 0.5, 0.0};
  pts[2].right_px.y() += 80.0;
  try {
    registerTable(rig, pts);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tt::calibration
