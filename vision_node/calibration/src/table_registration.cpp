#include "tt/calibration/table_registration.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tt/stereo/triangulator.hpp"

namespace tt::calibration {

std::array<Eigen::Vector3d, 4> tableCorners() {
  constexpr double kHalfLength = 2.74 / 2.0;
  constexpr double kHalfWidth = 1.525 / 2.0;
  return {Eigen::Vector3d(-kHalfLength, -kHalfWidth, 0.0),
          Eigen::Vector3d(-kHalfLength, kHalfWidth, 0.0),
          Eigen::Vector3d(kHalfLength, kHalfWidth, 0.0),
          Eigen::Vector3d(kHalfLength, -kHalfWidth, 0.0)};
}

TableRegistration registerTable(const camera::StereoRig& rig,
                                const std::vector<RegistrationPoint>& points) {
  const auto n = static_cast<Eigen::Index>(points.size());
  if (n < 3) {
    throw std::invalid_argument("registerTable: need at least 3 points, got " +
                                std::to_string(points.size()));
  }
  // The rig's current frame may be anything (e.g. the left camera's), so
  // no working-volume or match limits apply here.
  stereo::StereoConfig permissive;
  permissive.max_epipolar_px = 20.0;
  permissive.max_reprojection_px = 20.0;
  permissive.min_world = Eigen::Vector3d::Constant(-99.0);
  permissive.max_world = Eigen::Vector3d::Constant(99.0);
  const stereo::Triangulator triangulator(rig, permissive);
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = points[static_cast<std::size_t>(i)];
    stereo::StereoPoint sp;
    const auto status = triangulator.triangulate(p.left_px, Eigen::Matrix2d::Zero(), p.right_px,
                                                 Eigen::Matrix2d::Zero(), sp);
    if (status != stereo::StereoStatus::kOk) {
      throw std::invalid_argument("registerTable: point " + std::to_string(i) +
                                  " cannot be triangulated: " + stereo::toString(status) +
                                  " (epipolar distance " + std::to_string(sp.epipolar_px) + " px)");
    }
    src.col(i) = sp.position;
    dst.col(i) = p.world;
  }
  // Collinear world points leave a rotation about their line free.
  const Eigen::Vector3d mean = dst.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(dst.colwise() - mean);
  const auto& sv = svd.singularValues();
  if (!(sv(1) > 1e-3 * std::max(sv(0), 1e-12))) {
    throw std::invalid_argument("registerTable: the world points are (nearly) collinear");
  }
  TableRegistration out{rig, Eigen::Isometry3d::Identity(), {}, 0.0, 1.0};
  const Eigen::Matrix4d rigid = Eigen::umeyama(src, dst, false);
  const Eigen::Matrix4d similar = Eigen::umeyama(src, dst, true);
  out.scale = std::cbrt(similar.topLeftCorner<3, 3>().determinant());
  out.rig_to_world.matrix() = rigid;
  double sq = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = (out.rig_to_world * Eigen::Vector3d(src.col(i)) - dst.col(i)).norm();
    out.residuals_m.push_back(r);
    sq += r * r;
  }
  out.rms_m = std::sqrt(sq / static_cast<double>(n));
  const Eigen::Isometry3d world_to_rig = out.rig_to_world.inverse();
  const auto moved = [&](const camera::CameraModel& c) {
    return camera::CameraModel(c.width(), c.height(), c.intrinsics(), c.distortion(),
                               c.worldToCamera() * world_to_rig);
  };
  out.rig = camera::StereoRig{moved(rig.left), moved(rig.right)};
  return out;
}

}  // namespace tt::calibration
