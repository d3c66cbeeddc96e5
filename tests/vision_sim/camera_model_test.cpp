// CameraModel against OpenCV (projectPoints, undistortPoints) and against
// finite differences; lookAt geometry; rejection of invalid parameters.
#include "tt/camera/camera_model.hpp"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "tt/camera/opencv_interop.hpp"

namespace tt::camera {
namespace {

// A strongly distorted lens (stronger than any config default) so errors in
// the tangential or higher radial terms cannot hide.
CameraModel strongCamera() {
  const Intrinsics k{700.0, 705.0, 330.0, 235.0};
  const Distortion d{-0.28, 0.11, 0.0012, -0.0008, -0.02};
  return CameraModel(640, 480, k, d, lookAt({3.0, -0.8, 1.5}, {0.1, 0.2, 0.0}));
}

std::vector<Eigen::Vector3d> pointsInView(const CameraModel& camera, int count,
                                          std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  std::uniform_real_distribution<double> v(-0.33, 0.33);
  std::uniform_real_distribution<double> depth(0.8, 6.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    const double z = depth(rng);
    const Eigen::Vector3d pc(u(rng) * z, v(rng) * z, z);
    points.push_back(camera.cameraToWorld() * pc);
  }
  return points;
}

TEST(CameraModelTest, ProjectionMatchesOpenCvProjectPoints) {
  const CameraModel camera = strongCamera();
  const auto points = pointsInView(camera, 500, 7);
  std::vector<cv::Point3d> cv_points;
  for (const auto& p : points) {
    cv_points.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<cv::Point2d> cv_pixels;
  cv::projectPoints(cv_points, rvecCv(camera), tvecCv(camera), cameraMatrixCv(camera),
                    distCoeffsCv(camera), cv_pixels);
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d pixel;
    ASSERT_TRUE(camera.project(points[i], pixel));
    EXPECT_NEAR(pixel.x(), cv_pixels[i].x, 1e-8) << "point " << i;
    EXPECT_NEAR(pixel.y(), cv_pixels[i].y, 1e-8) << "point " << i;
  }
}

TEST(CameraModelTest, JacobianMatchesFiniteDifferences) {
  const CameraModel camera = strongCamera();
  for (const auto& p : pointsInView(camera, 50, 11)) {
    Eigen::Vector2d pixel;
    Eigen::Matrix<double, 2, 3> jacobian;
    ASSERT_TRUE(camera.project(p, pixel, jacobian));
    Eigen::Matrix<double, 2, 3> numeric;
    const double h = 1e-6;
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector2d plus;
      Eigen::Vector2d minus;
      ASSERT_TRUE(camera.project(p + h * Eigen::Vector3d::Unit(axis), plus));
      ASSERT_TRUE(camera.project(p - h * Eigen::Vector3d::Unit(axis), minus));
      numeric.col(axis) = (plus - minus) / (2.0 * h);
    }
    EXPECT_LT((jacobian - numeric).norm(), 1e-5 * numeric.norm()) << jacobian << "\n" << numeric;
  }
}

TEST(CameraModelTest, UndistortInvertsDistortAndMatchesOpenCv) {
  const CameraModel camera = strongCamera();
  std::vector<cv::Point2d> pixels;
  for (double v = 0.0; v <= 479.0; v += 479.0 / 12) {
    for (double u = 0.0; u <= 639.0; u += 639.0 / 16) {
      pixels.emplace_back(u, v);
    }
  }
  std::vector<cv::Point2d> cv_normalized;
  cv::undistortPoints(
      pixels, cv_normalized, cameraMatrixCv(camera), distCoeffsCv(camera), cv::noArray(),
      cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 500, 1e-15));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector2d pixel(pixels[i].x, pixels[i].y);
    const Eigen::Vector2d xy = camera.undistortToNormalized(pixel);
    // Round trip to the sensor pixel.
    EXPECT_LT((camera.distortNormalized(xy) - pixel).norm(), 1e-9) << "pixel " << i;
    // OpenCV's fixed-point iteration, run to convergence, agrees.
    EXPECT_NEAR(xy.x(), cv_normalized[i].x, 1e-7) << "pixel " << i;
    EXPECT_NEAR(xy.y(), cv_normalized[i].y, 1e-7) << "pixel " << i;
  }
}

TEST(CameraModelTest, RayThroughPixelProjectsBackToIt) {
  const CameraModel camera = strongCamera();
  const Eigen::Vector2d pixel(12.5, 461.25);
  const Eigen::Vector3d ray = camera.rayDirectionInWorld(pixel);
  EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
  for (double distance : {0.5, 2.0, 7.0}) {
    Eigen::Vector2d back;
    ASSERT_TRUE(camera.project(camera.centreInWorld() + distance * ray, back));
    EXPECT_LT((back - pixel).norm(), 1e-8);
  }
  // The undistorted pixel is where the ideal pinhole P = K[R|t] puts the point.
  const Eigen::Vector3d p = camera.centreInWorld() + 3.0 * ray;
  const Eigen::Vector3d h = camera.projectionMatrix() * p.homogeneous();
  EXPECT_LT((h.hnormalized() - camera.undistortPixel(pixel)).norm(), 1e-8);
}

TEST(CameraModelTest, PointsBehindTheCameraDoNotProject) {
  const CameraModel camera = strongCamera();
  const Eigen::Vector3d behind = camera.cameraToWorld() * Eigen::Vector3d(0.1, 0.1, -1.0);
  Eigen::Vector2d pixel(-7.0, -7.0);
  EXPECT_FALSE(camera.project(behind, pixel));
  EXPECT_EQ(pixel, Eigen::Vector2d(-7.0, -7.0));
  EXPECT_FALSE(camera.project(camera.centreInWorld(), pixel));
}

TEST(CameraModelTest, LookAtPutsTargetOnTheAxisAndUpUpward) {
  const Eigen::Vector3d eye(3.0, 0.5, 1.2);
  const Eigen::Vector3d target(-1.0, 0.0, 0.0);
  const Eigen::Isometry3d pose = lookAt(eye, target);
  const Eigen::Vector3d t_cam = pose * target;
  EXPECT_NEAR(t_cam.x(), 0.0, 1e-12);
  EXPECT_NEAR(t_cam.y(), 0.0, 1e-12);
  EXPECT_NEAR(t_cam.z(), (target - eye).norm(), 1e-12);
  // A point above the target appears higher in the image (smaller y).
  EXPECT_LT((pose * (target + Eigen::Vector3d(0, 0, 0.5))).y(), 0.0);
  // Looking along -x with z up, world +y (robot's right) is image right.
  const Eigen::Isometry3d along_minus_x = lookAt({2, 0, 0}, {0, 0, 0});
  EXPECT_GT((along_minus_x * Eigen::Vector3d(0, 0.3, 0)).x(), 0.0);
  EXPECT_THROW(lookAt(eye, eye), std::invalid_argument);
  EXPECT_THROW(lookAt({0, 0, 2}, {0, 0, 0}), std::invalid_argument);
}

TEST(CameraModelTest, InvalidParametersAreRejected) {
  const Intrinsics k{700.0, 700.0, 320.0, 240.0};
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  EXPECT_THROW(CameraModel(0, 480, k, {}, pose), std::invalid_argument);
  EXPECT_THROW(CameraModel(640, 480, Intrinsics{-1.0, 700.0, 320.0, 240.0}, {}, pose),
               std::invalid_argument);
  EXPECT_THROW(CameraModel(640, 480, Intrinsics{700.0, 700.0, 900.0, 240.0}, {}, pose),
               std::invalid_argument);
  Eigen::Isometry3d skewed = pose;
  skewed.linear()(0, 1) = 0.2;
  EXPECT_THROW(CameraModel(640, 480, k, {}, skewed), std::invalid_argument);
  Eigen::Isometry3d mirrored = pose;
  mirrored.linear()(0, 0) = -1.0;
  EXPECT_THROW(CameraModel(640, 480, k, {}, mirrored), std::invalid_argument);
}

TEST(CameraModelTest, OpenCvRoundTrip) {
  const CameraModel camera = strongCamera();
  const CameraModel copy = cameraFromCv(640, 480, cameraMatrixCv(camera), distCoeffsCv(camera),
                                        rvecCv(camera), tvecCv(camera));
  EXPECT_LT((copy.worldToCamera().matrix() - camera.worldToCamera().matrix()).norm(), 1e-12);
  EXPECT_EQ(copy.distortion().asArray(), camera.distortion().asArray());
  const cv::Mat eight = (cv::Mat_<double>(1, 8) << -0.2, 0.1, 0, 0, 0, 0.3, 0, 0);
  EXPECT_THROW(
      cameraFromCv(640, 480, cameraMatrixCv(camera), eight, rvecCv(camera), tvecCv(camera)),
      std::invalid_argument);
}

}  // namespace
}  // namespace tt::camera
