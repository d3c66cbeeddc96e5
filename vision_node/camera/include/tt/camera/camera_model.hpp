// One calibrated camera: pinhole intrinsics K, OpenCV's 5-coefficient lens
// distortion (k1, k2, p1, p2, k3) and the rigid transform world -> camera.
//
// The model is immutable after construction and every query is noexcept and
// allocation-free, so the per-frame vision path can call it freely.
// Conventions follow OpenCV exactly (cv::projectPoints, cv::undistortPoints):
// camera frame +z along the optical axis, +x to the image right, +y down;
// pixel (0, 0) is the centre of the top-left pixel.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace tt::camera {

/// OpenCV's plumb-bob distortion, in OpenCV's order.
struct Distortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;

  [[nodiscard]] std::array<double, 5> asArray() const noexcept { return {k1, k2, p1, p2, k3}; }
  [[nodiscard]] bool isZero() const noexcept {
    return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0;
  }
};

struct Intrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  [[nodiscard]] Eigen::Matrix3d matrix() const noexcept;
};

class CameraModel {
 public:
  /// Throws std::invalid_argument on a non-positive size or focal length, a
  /// principal point outside the image or a rotation that is not proper
  /// orthonormal (start-up time only).
  CameraModel(int width, int height, const Intrinsics& intrinsics, const Distortion& distortion,
              const Eigen::Isometry3d& world_to_camera);

  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] const Intrinsics& intrinsics() const noexcept { return intrinsics_; }
  [[nodiscard]] const Distortion& distortion() const noexcept { return distortion_; }
  /// p_camera = worldToCamera() * p_world.
  [[nodiscard]] const Eigen::Isometry3d& worldToCamera() const noexcept { return world_to_camera_; }
  [[nodiscard]] const Eigen::Isometry3d& cameraToWorld() const noexcept { return camera_to_world_; }
  /// Optical centre in world coordinates.
  [[nodiscard]] Eigen::Vector3d centreInWorld() const noexcept {
    return camera_to_world_.translation();
  }
  /// 3x4 matrix K [R | t] mapping world points to UNDISTORTED pixels; the
  /// linear triangulation works on undistorted pixels.
  [[nodiscard]] Eigen::Matrix<double, 3, 4> projectionMatrix() const noexcept;

  /// World point -> distorted pixel (what the sensor sees). Returns false and
  /// leaves `pixel` untouched when the point is not in front of the camera.
  /// Does not check the image bounds (see isInside).
  bool project(const Eigen::Vector3d& p_world, Eigen::Vector2d& pixel) const noexcept;
  /// Same, with the 2x3 Jacobian d pixel / d p_world (for refinement).
  bool project(const Eigen::Vector3d& p_world, Eigen::Vector2d& pixel,
               Eigen::Matrix<double, 2, 3>& jacobian) const noexcept;

  /// Normalised undistorted image coordinates (x/z, y/z) -> distorted pixel.
  [[nodiscard]] Eigen::Vector2d distortNormalized(const Eigen::Vector2d& xy) const noexcept;
  /// Distorted pixel -> normalised undistorted coordinates (x/z, y/z), by
  /// Newton iterations to 1e-12; exact inverse of distortNormalized within the
  /// region where the distortion is monotonic.
  [[nodiscard]] Eigen::Vector2d undistortToNormalized(const Eigen::Vector2d& pixel) const noexcept;
  /// Distorted pixel -> the pixel an ideal (distortion-free) camera with the
  /// same K would see.
  [[nodiscard]] Eigen::Vector2d undistortPixel(const Eigen::Vector2d& pixel) const noexcept;
  /// Unit direction, in world coordinates, of the ray through a distorted pixel.
  [[nodiscard]] Eigen::Vector3d rayDirectionInWorld(const Eigen::Vector2d& pixel) const noexcept;

  /// True when the pixel lies at least `margin` pixels inside the image.
  [[nodiscard]] bool isInside(const Eigen::Vector2d& pixel, double margin = 0.0) const noexcept;

 private:
  int width_;
  int height_;
  Intrinsics intrinsics_;
  Distortion distortion_;
  Eigen::Isometry3d world_to_camera_;
  Eigen::Isometry3d camera_to_world_;
};

/// world -> camera transform of a camera at `eye` looking at `target`, with
/// the image's "up" (-y of the camera) as close as possible to `up`.
/// Throws std::invalid_argument when eye == target or up is parallel to the
/// viewing direction.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace tt::camera
