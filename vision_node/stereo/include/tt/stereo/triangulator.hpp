// Triangulation of one ball seen by both cameras of a calibrated rig.
//
// Distorted detector centres are undistorted through tt_camera, checked for
// epipolar consistency (a false match, e.g. the ball in one image and a
// distractor in the other, lies off the epipolar line), triangulated by the
// linear DLT on normalised coordinates, then refined by Gauss-Newton on the
// covariance-weighted reprojection error in the distorted images. The world
// frame is the rig's (extrinsics from the table registration). Immutable
// after construction; triangulate() is noexcept and allocation-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "tt/camera/stereo_rig.hpp"
#include "tt/stereo/stereo_config.hpp"

namespace tt::stereo {

enum class StereoStatus : std::uint8_t {
  kOk,
  kEpipolarMismatch,      // the two centres are not images of one point
  kDegenerate,            // rays (nearly) parallel or non-finite input
  kBehindCamera,          // the point is not in front of both cameras
  kOutsideVolume,         // outside the configured working volume
  kReprojectionTooLarge,  // refined residual above max_reprojection_px
  kSizeMismatch           // image radius inconsistent with the depth
};

/// One camera's ball centre as the detector reports it.
struct BallMeasurement {
  Eigen::Vector2d centre_px{0.0, 0.0};                  // distorted pixels
  Eigen::Matrix2d covariance{Eigen::Matrix2d::Zero()};  // px^2
  double radius_px = 0.0;  // <= 0: unknown, no size check for this camera
};

const char* toString(StereoStatus status) noexcept;

struct StereoPoint {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  // world, m
  /// Position covariance (m^2) propagated from the pixel covariances.
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Zero()};
  /// The linear (DLT) estimate, before refinement.
  Eigen::Vector3d linear_position{Eigen::Vector3d::Zero()};
  double epipolar_px = 0.0;          // max of both epipolar distances
  double reprojection_rms_px = 0.0;  // refined, over the 4 residuals
  /// Detected over expected image radius per camera (triangulateBall only).
  double radius_ratio[2] = {0.0, 0.0};
  int iterations = 0;
};

class Triangulator {
 public:
  Triangulator(const camera::StereoRig& rig, const StereoConfig& config);

  /// `left_px`, `right_px`: distorted pixel centres; `*_cov`: their 2x2
  /// covariances (px^2), floored at (0.01 px)^2 so a perfect fit still
  /// weighs. Fills `out` (also on a failed check, for diagnostics).
  StereoStatus triangulate(const Eigen::Vector2d& left_px, const Eigen::Matrix2d& left_cov,
                           const Eigen::Vector2d& right_px, const Eigen::Matrix2d& right_cov,
                           StereoPoint& out) const noexcept;

  /// triangulate() plus the size check: each camera's detected radius must
  /// be within max_radius_error of the ball's radius imaged at the
  /// triangulated distance.
  StereoStatus triangulateBall(const BallMeasurement& left, const BallMeasurement& right,
                               StereoPoint& out) const noexcept;

  /// Image radius (px) of the ball at world point `p` in camera `side`.
  [[nodiscard]] double expectedRadiusPx(camera::Side side, const Eigen::Vector3d& p) const noexcept;

  /// Max of the two point-to-epipolar-line distances (px, undistorted) for
  /// distorted pixel centres.
  [[nodiscard]] double epipolarDistance(const Eigen::Vector2d& left_px,
                                        const Eigen::Vector2d& right_px) const noexcept;

  /// Fundamental matrix of undistorted pixels: x_r^T F x_l = 0.
  [[nodiscard]] const Eigen::Matrix3d& fundamental() const noexcept { return fundamental_; }
  [[nodiscard]] const camera::StereoRig& rig() const noexcept { return rig_; }
  [[nodiscard]] const StereoConfig& config() const noexcept { return config_; }

 private:
  camera::StereoRig rig_;
  StereoConfig config_;
  Eigen::Matrix3d fundamental_;
};

}  // namespace tt::stereo
