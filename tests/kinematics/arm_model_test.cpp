#include "tt/kinematics/arm_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "test_model.hpp"
#include "tt/core/config.hpp"
#include "tt/kinematics/forward_kinematics.hpp"

namespace tt::kinematics {
namespace {

std::string robotYaml() {
  std::ifstream in(std::string(TT_CONFIG_DIR) + "/robot.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

ArmModel loadText(const std::string& text) {
  const auto root = tt::config::Reader::fromString(text, "test.yaml");
  ArmModel model = ArmModel::fromConfig(root);
  root.finish();
  return model;
}

std::string replaceFirst(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

TEST(ArmModel, DefaultConfigMatchesTheDesign) {
  const ArmModel& model = testing::defaultArm();
  EXPECT_TRUE(model.shoulderInWorld().translation().isApprox(Vector3(1.5, 0.1, 0.63)));
  // DESIGN.md section 4: all a_i = 0, d = (0, 0, 0.30, 0, 0.27, 0, d7).
  const double d[] = {0.0, 0.0, 0.30, 0.0, 0.27, 0.0, 0.20};
  for (int i = 0; i < kJointCount; ++i) {
    EXPECT_EQ(model.dh()[static_cast<std::size_t>(i)].a, 0.0);
    EXPECT_NEAR(model.dh()[static_cast<std::size_t>(i)].d, d[i], 1e-12);
  }
  EXPECT_TRUE(model.withinLimits(model.ready()));
  EXPECT_TRUE((model.limits().max_velocity.array() > 0).all());
}

TEST(ArmModel, BaseAxisMakesTenDegreesWithTheCoronalPlane) {
  const ArmModel& model = testing::defaultArm();
  const Vector3 z0 = model.baseInWorld().linear().col(2);
  // The coronal plane is the world y-z plane (normal x): angle = asin(|z0 . x|).
  EXPECT_NEAR(std::asin(std::abs(z0.x())), 10.0 * std::numbers::pi / 180.0, 1e-9);
  // With theta1 = 0 the shoulder pitch axis (joint 2, z1) is parallel to world y.
  KinematicsData data;
  JointVector q = model.ready();
  q(0) = 0.0;
  forwardKinematics(model, q, data);
  EXPECT_NEAR(std::abs(data.frames[1].linear().col(2).y()), 1.0, 1e-12);
}

TEST(ArmModel, SphericalShoulderAndWrist) {
  const ArmModel& model = testing::defaultArm();
  KinematicsData data;
  std::mt19937 rng(1);
  for (int k = 0; k < 20; ++k) {
    forwardKinematics(model, testing::randomConfiguration(model, rng), data);
    const Vector3 shoulder = model.shoulderInWorld().translation();
    for (int i = 0; i < 3; ++i) {
      EXPECT_LT((data.frames[static_cast<std::size_t>(i)].translation() - shoulder).norm(), 1e-12);
    }
    EXPECT_NEAR((data.frames[3].translation() - shoulder).norm(), 0.30, 1e-12);  // elbow
    EXPECT_NEAR((data.frames[5].translation() - data.frames[3].translation()).norm(), 0.27, 1e-12);
    EXPECT_NEAR((data.racket.translation() - data.frames[5].translation()).norm(), 0.20, 1e-12);
  }
}

TEST(ArmModel, RejectsBadConfigWithFileKeyAndValue) {
  const std::string good = robotYaml();
  EXPECT_NO_THROW(loadText(good));
  const auto expectError = [](const std::string& text, const std::string& needle) {
    try {
      loadText(text);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const tt::config::ConfigError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(needle));
      EXPECT_THAT(e.what(), ::testing::HasSubstr("test.yaml"));
    }
  };
  expectError(replaceFirst(good, "max_velocity: 5.0", "max_velocity: -1"),
              "robot.joints[0].max_velocity");
  expectError(replaceFirst(good, "min: -1.9", "min: 2.5"), "robot.joints[0].max");
  expectError(replaceFirst(good, "ready: 1.034", "ready: 3.0"), "robot.joints[0].ready");
  expectError(replaceFirst(good, "position: [1.5, 0.1, 0.63]", "position: [1.5, 0.1]"),
              "robot.shoulder.position");
  expectError(replaceFirst(good, "      max_acceleration: 40.0\n",
                           "      max_acceleration: 40.0\n      colour: red\n"),
              "colour");
  // Six joints instead of seven.
  const auto last = good.find("    - name: racket_roll");
  const auto racket = good.find("  racket:");
  std::string six = good;
  six.erase(last, racket - last);
  expectError(six, "exactly 7 joints");
  EXPECT_THROW(ArmModel::loadFile("/nonexistent/robot.yaml"), tt::config::ConfigError);
}

}  // namespace
}  // namespace tt::kinematics
