// Ellipse fitting on subpixel edge points, written here because OpenCV 4.6's
// fitEllipseDirect/AMS fail silently on near-circular contours of >~100
// points and plain fitEllipse can be wildly wrong (DESIGN.md section 6).
//
// Two stages: a numerically stable direct algebraic fit (Fitzgibbon's
// ellipse-specific least squares in Halir and Flusser's block form, on
// Hartley-normalised points) gives the start; a robust geometric refinement
// (Levenberg-Marquardt on Sampson distances with Tukey IRLS weights) gives
// the answer and a centre covariance. Everything is fixed-size Eigen: no heap.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>

namespace tt::detection {

/// An ellipse as centre c and a symmetric positive definite shape matrix M:
/// points p with (p - c)^T M (p - c) = 1. This form has no singularity for
/// circles (unlike an axis angle), which is what balls mostly are.
struct Ellipse {
  Eigen::Vector2d centre{0.0, 0.0};
  Eigen::Matrix2d shape{Eigen::Matrix2d::Identity()};

  [[nodiscard]] double semiMajor() const noexcept;
  [[nodiscard]] double semiMinor() const noexcept;
  /// Angle of the major axis from +x (image u), radians in (-pi/2, pi/2].
  [[nodiscard]] double angle() const noexcept;
  static Ellipse circle(const Eigen::Vector2d& centre, double radius) noexcept;
};

enum class FitStatus { kOk, kTooFewPoints, kNotAnEllipse, kDiverged };

struct GeometricFitOptions {
  int max_iterations = 20;
  /// Tukey biweight cut-off in robust standard deviations (MAD based).
  double tukey_c = 4.685;
  /// Residual scale floor (px) so an exact fit does not reject every point.
  double min_sigma_px = 0.02;
};

struct GeometricFitResult {
  Ellipse ellipse;
  /// Covariance of the centre (px^2), from sigma^2 (J^T W J)^-1.
  Eigen::Matrix2d centre_covariance{Eigen::Matrix2d::Zero()};
  /// Weighted RMS of the Sampson distances of the inliers (px).
  double rms_px = 0.0;
  int inliers = 0;
  int iterations = 0;
};

/// Direct ellipse-specific algebraic fit; needs >= 5 points (6 recommended).
FitStatus fitEllipseAlgebraic(std::span<const Eigen::Vector2d> points, Ellipse& out) noexcept;

/// Robust geometric refinement from `start`. `weights_scratch` must hold at
/// least points.size() doubles (caller-owned so the call never allocates).
FitStatus refineEllipseGeometric(std::span<const Eigen::Vector2d> points, const Ellipse& start,
                                 const GeometricFitOptions& options,
                                 std::span<double> weights_scratch,
                                 std::span<double> residual_scratch,
                                 GeometricFitResult& out) noexcept;

/// Sampson (first-order orthogonal) distance of p to the ellipse, signed
/// positive outside; exposed for tests.
double sampsonDistance(const Ellipse& e, const Eigen::Vector2d& p) noexcept;

}  // namespace tt::detection
