#include "tt/camera/camera_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tt::camera {
namespace {

// d(distorted normalised coords) / d(undistorted normalised coords).
Eigen::Matrix2d distortionJacobian(const Distortion& d, double x, double y) noexcept {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const double dradial_dr2 = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);
  Eigen::Matrix2d j;
  j(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
  j(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
  j(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
  j(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
  return j;
}

Eigen::Vector2d distortUnit(const Distortion& d, double x, double y) noexcept {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

}  // namespace

Eigen::Matrix3d Intrinsics::matrix() const noexcept {
  Eigen::Matrix3d k;
  k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return k;
}

CameraModel::CameraModel(int width, int height, const Intrinsics& intrinsics,
                         const Distortion& distortion, const Eigen::Isometry3d& world_to_camera)
    : width_(width),
      height_(height),
      intrinsics_(intrinsics),
      distortion_(distortion),
      world_to_camera_(world_to_camera),
      camera_to_world_(world_to_camera.inverse()) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("camera size must be positive, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  if (!(intrinsics.fx > 0.0) || !(intrinsics.fy > 0.0)) {
    throw std::invalid_argument(
        "focal lengths must be positive, got fx=" + std::to_string(intrinsics.fx) +
        " fy=" + std::to_string(intrinsics.fy));
  }
  if (!(intrinsics.cx >= 0.0 && intrinsics.cx <= width && intrinsics.cy >= 0.0 &&
        intrinsics.cy <= height)) {
    throw std::invalid_argument("principal point (" + std::to_string(intrinsics.cx) + ", " +
                                std::to_string(intrinsics.cy) + ") lies outside the image");
  }
  const Eigen::Matrix3d r = world_to_camera.linear();
  const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (!(orthogonality < 1e-6) || !(std::abs(r.determinant() - 1.0) < 1e-6)) {
    throw std::invalid_argument(
        "rotation is not a proper rotation (|R^T R - I| = " + std::to_string(orthogonality) +
        ", det = " + std::to_string(r.determinant()) + ")");
  }
  if (!world_to_camera.translation().allFinite()) {
    throw std::invalid_argument("translation is not finite");
  }
}

Eigen::Matrix<double, 3, 4> CameraModel::projectionMatrix() const noexcept {
  Eigen::Matrix<double, 3, 4> rt;
  rt.leftCols<3>() = world_to_camera_.linear();
  rt.col(3) = world_to_camera_.translation();
  return intrinsics_.matrix() * rt;
}

bool CameraModel::project(const Eigen::Vector3d& p_world, Eigen::Vector2d& pixel) const noexcept {
  const Eigen::Vector3d pc = world_to_camera_ * p_world;
  if (!(pc.z() > 1e-9)) {
    return false;
  }
  pixel = distortNormalized({pc.x() / pc.z(), pc.y() / pc.z()});
  return true;
}

bool CameraModel::project(const Eigen::Vector3d& p_world, Eigen::Vector2d& pixel,
                          Eigen::Matrix<double, 2, 3>& jacobian) const noexcept {
  const Eigen::Vector3d pc = world_to_camera_ * p_world;
  if (!(pc.z() > 1e-9)) {
    return false;
  }
  const double inv_z = 1.0 / pc.z();
  const double x = pc.x() * inv_z;
  const double y = pc.y() * inv_z;
  pixel = distortNormalized({x, y});
  Eigen::Matrix<double, 2, 3> d_normalized;
  d_normalized << inv_z, 0.0, -x * inv_z, 0.0, inv_z, -y * inv_z;
  const Eigen::Matrix2d focal = Eigen::Vector2d(intrinsics_.fx, intrinsics_.fy).asDiagonal();
  jacobian =
      focal * distortionJacobian(distortion_, x, y) * d_normalized * world_to_camera_.linear();
  return true;
}

Eigen::Vector2d CameraModel::distortNormalized(const Eigen::Vector2d& xy) const noexcept {
  const Eigen::Vector2d d = distortUnit(distortion_, xy.x(), xy.y());
  return {intrinsics_.fx * d.x() + intrinsics_.cx, intrinsics_.fy * d.y() + intrinsics_.cy};
}

Eigen::Vector2d CameraModel::undistortToNormalized(const Eigen::Vector2d& pixel) const noexcept {
  Eigen::Vector2d target((pixel.x() - intrinsics_.cx) / intrinsics_.fx,
                         (pixel.y() - intrinsics_.cy) / intrinsics_.fy);
  if (distortion_.isZero()) {
    return target;
  }
  // Newton on distort(x) = target; converges in 3-5 steps for real lenses.
  Eigen::Vector2d x = target;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::Vector2d residual = distortUnit(distortion_, x.x(), x.y()) - target;
    if (residual.squaredNorm() < 1e-26) {
      break;
    }
    const Eigen::Matrix2d j = distortionJacobian(distortion_, x.x(), x.y());
    const double det = j.determinant();
    if (!(std::abs(det) > 1e-12)) {
      break;  // outside the monotonic region: keep the best estimate
    }
    x -= j.inverse() * residual;
  }
  return x;
}

Eigen::Vector2d CameraModel::undistortPixel(const Eigen::Vector2d& pixel) const noexcept {
  const Eigen::Vector2d xy = undistortToNormalized(pixel);
  return {intrinsics_.fx * xy.x() + intrinsics_.cx, intrinsics_.fy * xy.y() + intrinsics_.cy};
}

Eigen::Vector3d CameraModel::rayDirectionInWorld(const Eigen::Vector2d& pixel) const noexcept {
  const Eigen::Vector2d xy = undistortToNormalized(pixel);
  return (camera_to_world_.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)).normalized();
}

bool CameraModel::isInside(const Eigen::Vector2d& pixel, double margin) const noexcept {
  return pixel.x() >= -0.5 + margin && pixel.y() >= -0.5 + margin &&
         pixel.x() <= width_ - 0.5 - margin && pixel.y() <= height_ - 0.5 - margin;
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = target - eye;
  if (!(forward.norm() > 1e-9)) {
    throw std::invalid_argument("lookAt: eye and target coincide");
  }
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x_raw = z.cross(up);  // image right
  if (!(x_raw.norm() > 1e-9)) {
    throw std::invalid_argument("lookAt: up is parallel to the viewing direction");
  }
  // Camera axes in world: z forward, x right, y = z cross x points down.
  const Eigen::Vector3d x = x_raw.normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d camera_to_world_rotation;
  camera_to_world_rotation.col(0) = x;
  camera_to_world_rotation.col(1) = y;
  camera_to_world_rotation.col(2) = z;
  Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
  camera_to_world.linear() = camera_to_world_rotation;
  camera_to_world.translation() = eye;
  return camera_to_world.inverse();
}

}  // namespace tt::camera
