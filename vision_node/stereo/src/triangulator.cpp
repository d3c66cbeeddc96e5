#include "tt/stereo/triangulator.hpp"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace tt::stereo {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

double lineDistance(const Eigen::Vector3d& line, const Eigen::Vector3d& point) noexcept {
  const double n = std::hypot(line.x(), line.y());
  return n > 0.0 ? std::abs(line.dot(point)) / n : 0.0;
}

Eigen::Matrix2d information(const Eigen::Matrix2d& cov) noexcept {
  constexpr double kFloor = 1e-4;  // (0.01 px)^2
  Eigen::Matrix2d c = cov;
  if (!std::isfinite(c.sum())) c.setZero();
  c = 0.5 * (c + c.transpose()).eval();
  c.diagonal().array() += kFloor;
  const double det = c.determinant();
  if (!(det > 0.0)) return Eigen::Matrix2d::Identity() / kFloor;
  return c.inverse();
}

}  // namespace

const char* toString(StereoStatus status) noexcept {
  switch (status) {
    case StereoStatus::kOk:
      return "ok";
    case StereoStatus::kEpipolarMismatch:
      return "epipolar mismatch";
    case StereoStatus::kDegenerate:
      return "degenerate";
    case StereoStatus::kBehindCamera:
      return "behind camera";
    case StereoStatus::kOutsideVolume:
      return "outside volume";
    case StereoStatus::kReprojectionTooLarge:
      return "reprojection too large";
    case StereoStatus::kSizeMismatch:
      return "size mismatch";
  }
  return "unknown";
}

Triangulator::Triangulator(const camera::StereoRig& rig, const StereoConfig& config)
    : rig_(rig), config_(config) {
  // p_r = R p_l + t between the two camera frames; E = [t]x R.
  const Eigen::Isometry3d left_to_right = rig_.right.worldToCamera() * rig_.left.cameraToWorld();
  const Eigen::Matrix3d essential = skew(left_to_right.translation()) * left_to_right.linear();
  const Eigen::Matrix3d kl_inv = rig_.left.intrinsics().matrix().inverse();
  const Eigen::Matrix3d kr_inv = rig_.right.intrinsics().matrix().inverse();
  fundamental_ = kr_inv.transpose() * essential * kl_inv;
}

double Triangulator::epipolarDistance(const Eigen::Vector2d& left_px,
                                      const Eigen::Vector2d& right_px) const noexcept {
  const Eigen::Vector3d xl = rig_.left.undistortPixel(left_px).homogeneous();
  const Eigen::Vector3d xr = rig_.right.undistortPixel(right_px).homogeneous();
  return std::max(lineDistance(fundamental_ * xl, xr),
                  lineDistance(fundamental_.transpose() * xr, xl));
}

StereoStatus Triangulator::triangulate(const Eigen::Vector2d& left_px,
                                       const Eigen::Matrix2d& left_cov,
                                       const Eigen::Vector2d& right_px,
                                       const Eigen::Matrix2d& right_cov,
                                       StereoPoint& out) const noexcept {
  out = StereoPoint{};
  if (!std::isfinite(left_px.sum()) || !std::isfinite(right_px.sum())) {
    return StereoStatus::kDegenerate;
  }
  out.epipolar_px = epipolarDistance(left_px, right_px);
  if (!(out.epipolar_px <= config_.max_epipolar_px)) return StereoStatus::kEpipolarMismatch;

  // Linear DLT on normalised undistorted coordinates, P = [R | t].
  const camera::CameraModel* cams[2] = {&rig_.left, &rig_.right};
  const Eigen::Vector2d pixels[2] = {left_px, right_px};
  Eigen::Matrix4d a;
  Eigen::Vector3d rays[2];
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d n = cams[i]->undistortToNormalized(pixels[i]);
    const Eigen::Matrix<double, 3, 4> p = cams[i]->worldToCamera().matrix().topRows<3>();
    const Eigen::Index r = Eigen::Index{2} * i;
    a.row(r) = n.x() * p.row(2) - p.row(0);
    a.row(r + 1) = n.y() * p.row(2) - p.row(1);
    a.row(r).normalize();
    a.row(r + 1).normalize();
    rays[i] = cams[i]->cameraToWorld().linear() * Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
  }
  // Rays within 0.05 degrees of parallel give no depth.
  if (rays[0].cross(rays[1]).norm() < 1e-3) return StereoStatus::kDegenerate;
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (!(std::abs(h(3)) > 1e-12)) return StereoStatus::kDegenerate;
  Eigen::Vector3d x = h.head<3>() / h(3);
  out.linear_position = x;
  for (const auto* cam : cams) {
    if (!((cam->worldToCamera() * x).z() > 0.0)) return StereoStatus::kBehindCamera;
  }

  // Gauss-Newton on the covariance-weighted reprojection error in the
  // distorted images (where the detector measured).
  const Eigen::Matrix2d info[2] = {information(left_cov), information(right_cov)};
  Eigen::Matrix3d h_mat = Eigen::Matrix3d::Identity();
  double sq = 0.0;
  int it = 0;
  bool converged = false;
  for (;; ++it) {
    // Evaluate residual, Hessian and gradient at x; stop or step.
    h_mat.setZero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    sq = 0.0;
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d px;
      Eigen::Matrix<double, 2, 3> j;
      if (!cams[i]->project(x, px, j)) return StereoStatus::kBehindCamera;
      const Eigen::Vector2d r = px - pixels[i];
      sq += r.squaredNorm();
      h_mat += j.transpose() * info[i] * j;
      g += j.transpose() * info[i] * r;
    }
    if (converged || it >= config_.refine_iterations) break;
    const Eigen::Vector3d delta = -h_mat.ldlt().solve(g);
    if (!std::isfinite(delta.sum())) return StereoStatus::kDegenerate;
    x += delta;
    converged = delta.norm() < 1e-10;
  }
  out.position = x;
  out.iterations = it;
  out.reprojection_rms_px = std::sqrt(sq / 4.0);
  out.covariance = h_mat.inverse();
  if (!std::isfinite(out.covariance.sum())) return StereoStatus::kDegenerate;
  if ((x.array() < config_.min_world.array()).any() ||
      (x.array() > config_.max_world.array()).any()) {
    return StereoStatus::kOutsideVolume;
  }
  if (out.reprojection_rms_px > config_.max_reprojection_px) {
    return StereoStatus::kReprojectionTooLarge;
  }
  return StereoStatus::kOk;
}

double Triangulator::expectedRadiusPx(camera::Side side, const Eigen::Vector3d& p) const noexcept {
  const camera::CameraModel& cam = rig_.camera(side);
  const double distance = (cam.centreInWorld() - p).norm();
  const double r = config_.ball_radius_m;
  if (!(distance > r)) return 0.0;
  // Angular radius asin(r / d), through the mean focal length.
  const double f = 0.5 * (cam.intrinsics().fx + cam.intrinsics().fy);
  return f * std::tan(std::asin(r / distance));
}

StereoStatus Triangulator::triangulateBall(const BallMeasurement& left,
                                           const BallMeasurement& right,
                                           StereoPoint& out) const noexcept {
  const StereoStatus status =
      triangulate(left.centre_px, left.covariance, right.centre_px, right.covariance, out);
  if (status != StereoStatus::kOk) return status;
  const BallMeasurement* m[2] = {&left, &right};
  bool consistent = true;
  for (int i = 0; i < 2; ++i) {
    if (!(m[i]->radius_px > 0.0)) continue;
    const double expected = expectedRadiusPx(static_cast<camera::Side>(i), out.position);
    out.radius_ratio[i] = expected > 0.0 ? m[i]->radius_px / expected : 0.0;
    if (!(std::abs(out.radius_ratio[i] - 1.0) <= config_.max_radius_error)) consistent = false;
  }
  return consistent ? StereoStatus::kOk : StereoStatus::kSizeMismatch;
}

}  // namespace tt::stereo
