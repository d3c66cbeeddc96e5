#include "tt/detection/ellipse_fit.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace tt::detection {
namespace {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

bool isPositiveDefinite(const Eigen::Matrix2d& m) noexcept {
  return m(0, 0) > 0.0 && m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) > 0.0 && std::isfinite(m.sum());
}

Vec5 pack(const Ellipse& e) noexcept {
  Vec5 v;
  v << e.centre.x(), e.centre.y(), e.shape(0, 0), e.shape(0, 1), e.shape(1, 1);
  return v;
}

Ellipse unpack(const Vec5& v) noexcept {
  Ellipse e;
  e.centre = {v(0), v(1)};
  e.shape << v(2), v(3), v(3), v(4);
  return e;
}

// Sampson distance e = G / |grad G| with G = d^T M d - 1 and its gradient
// with respect to (cx, cy, p, q, r); analytic (checked against finite
// differences in the tests).
double residualAndGradient(const Ellipse& e, const Eigen::Vector2d& point,
                           Vec5* gradient) noexcept {
  const Eigen::Vector2d d = point - e.centre;
  const Eigen::Vector2d m = e.shape * d;
  const double g_value = d.dot(m) - 1.0;
  const double n = std::max(m.norm(), 1e-12);
  const double grad_norm = 2.0 * n;
  const double residual = g_value / grad_norm;
  if (gradient != nullptr) {
    Vec5 dg;  // dG/dtheta
    dg << -2.0 * m.x(), -2.0 * m.y(), d.x() * d.x(), 2.0 * d.x() * d.y(), d.y() * d.y();
    const Eigen::Vector2d mm = e.shape * m;
    Vec5 dn;  // d|m|/dtheta
    dn << -mm.x() / n, -mm.y() / n, m.x() * d.x() / n, (m.x() * d.y() + m.y() * d.x()) / n,
        m.y() * d.y() / n;
    *gradient = (dg * grad_norm - g_value * 2.0 * dn) / (grad_norm * grad_norm);
  }
  return residual;
}

double robustScale(std::span<const Eigen::Vector2d> points, const Ellipse& e,
                   std::span<double> residuals, double floor) noexcept {
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    residuals[i] = std::abs(residualAndGradient(e, points[i], nullptr));
  }
  auto mid = residuals.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(residuals.begin(), mid, residuals.begin() + static_cast<std::ptrdiff_t>(n));
  return std::max(1.4826 * *mid, floor);
}

}  // namespace

double Ellipse::semiMajor() const noexcept {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(shape);
  return 1.0 / std::sqrt(std::max(es.eigenvalues()(0), 1e-300));
}

double Ellipse::semiMinor() const noexcept {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(shape);
  return 1.0 / std::sqrt(std::max(es.eigenvalues()(1), 1e-300));
}

double Ellipse::angle() const noexcept {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(shape);
  const Eigen::Vector2d major = es.eigenvectors().col(0);  // smallest eigenvalue
  double a = std::atan2(major.y(), major.x());
  if (a <= -std::numbers::pi / 2) a += std::numbers::pi;
  if (a > std::numbers::pi / 2) a -= std::numbers::pi;
  return a;
}

Ellipse Ellipse::circle(const Eigen::Vector2d& centre, double radius) noexcept {
  Ellipse e;
  e.centre = centre;
  e.shape = Eigen::Matrix2d::Identity() / (radius * radius);
  return e;
}

double sampsonDistance(const Ellipse& e, const Eigen::Vector2d& p) noexcept {
  return residualAndGradient(e, p, nullptr);
}

FitStatus fitEllipseAlgebraic(std::span<const Eigen::Vector2d> points, Ellipse& out) noexcept {
  const std::size_t n = points.size();
  if (n < 5) return FitStatus::kTooFewPoints;
  // Hartley normalisation: zero mean, unit RMS radius, so the scatter matrix is
  // well conditioned whatever the pixel coordinates.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(n);
  double spread = 0.0;
  for (const auto& p : points) spread += (p - mean).squaredNorm();
  const double scale = std::sqrt(spread / static_cast<double>(n));
  if (!(scale > 1e-9)) return FitStatus::kNotAnEllipse;

  Eigen::Matrix3d s1 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d s2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d s3 = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector2d q = (p - mean) / scale;
    const Eigen::Vector3d quadratic(q.x() * q.x(), q.x() * q.y(), q.y() * q.y());
    const Eigen::Vector3d linear(q.x(), q.y(), 1.0);
    s1 += quadratic * quadratic.transpose();
    s2 += quadratic * linear.transpose();
    s3 += linear * linear.transpose();
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> s3_lu(s3);
  if (!s3_lu.isInvertible()) return FitStatus::kNotAnEllipse;
  const Eigen::Matrix3d t = -s3_lu.solve(s2.transpose());
  const Eigen::Matrix3d reduced = s1 + s2 * t;
  // Premultiply by the inverse of the constraint matrix C1 = [0 0 2; 0 -1 0; 2 0 0].
  Eigen::Matrix3d m;
  m.row(0) = reduced.row(2) / 2.0;
  m.row(1) = -reduced.row(1);
  m.row(2) = reduced.row(0) / 2.0;
  const Eigen::EigenSolver<Eigen::Matrix3d> es(m);
  if (es.info() != Eigen::Success) return FitStatus::kNotAnEllipse;
  int chosen = -1;
  double best = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = es.eigenvectors().col(i).real();
    const double condition = 4.0 * v(0) * v(2) - v(1) * v(1);
    if (condition > best) {
      best = condition;
      chosen = i;
    }
  }
  if (chosen < 0) return FitStatus::kNotAnEllipse;
  const Eigen::Vector3d a1 = es.eigenvectors().col(chosen).real();
  const Eigen::Vector3d a2 = t * a1;
  const double a = a1(0), b = a1(1), c = a1(2), d = a2(0), e = a2(1), f = a2(2);
  Eigen::Matrix2d quad;
  quad << 2.0 * a, b, b, 2.0 * c;
  const Eigen::Vector2d centre_n = quad.partialPivLu().solve(Eigen::Vector2d(-d, -e));
  const double at_centre = a * centre_n.x() * centre_n.x() + b * centre_n.x() * centre_n.y() +
                           c * centre_n.y() * centre_n.y() + d * centre_n.x() + e * centre_n.y() +
                           f;
  if (!(std::abs(at_centre) > 1e-300)) return FitStatus::kNotAnEllipse;
  Eigen::Matrix2d shape_n;
  shape_n << a, b / 2.0, b / 2.0, c;
  shape_n /= -at_centre;
  if (!isPositiveDefinite(shape_n)) return FitStatus::kNotAnEllipse;
  out.centre = mean + scale * centre_n;
  out.shape = shape_n / (scale * scale);
  return FitStatus::kOk;
}

FitStatus refineEllipseGeometric(std::span<const Eigen::Vector2d> points, const Ellipse& start,
                                 const GeometricFitOptions& options,
                                 std::span<double> weights_scratch,
                                 std::span<double> residual_scratch,
                                 GeometricFitResult& out) noexcept {
  const std::size_t n = points.size();
  if (n < 6 || weights_scratch.size() < n || residual_scratch.size() < n) {
    return FitStatus::kTooFewPoints;
  }
  if (!isPositiveDefinite(start.shape)) return FitStatus::kNotAnEllipse;

  Ellipse current = start;
  double lambda = 1e-3;
  Mat5 h = Mat5::Zero();
  int iteration = 0;
  double sigma = options.min_sigma_px;
  for (; iteration < options.max_iterations; ++iteration) {
    // Tukey IRLS weights from a MAD scale: edge points on an occluder or a
    // highlight get weight zero instead of pulling the centre.
    sigma = robustScale(points, current, residual_scratch, options.min_sigma_px);
    const double cut = options.tukey_c * sigma;
    h.setZero();
    Vec5 b = Vec5::Zero();
    double cost = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      Vec5 j;
      const double r = residualAndGradient(current, points[i], &j);
      const double u = r / cut;
      const double w = std::abs(u) < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
      weights_scratch[i] = w;
      h.noalias() += w * j * j.transpose();
      b += w * r * j;
      cost += w * r * r;
    }
    bool accepted = false;
    Vec5 delta = Vec5::Zero();
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Mat5 damped = h;
      damped.diagonal() += lambda * h.diagonal().cwiseMax(1e-12);
      delta = damped.ldlt().solve(-b);
      const Ellipse trial = unpack(pack(current) + delta);
      if (!isPositiveDefinite(trial.shape)) {
        lambda *= 10.0;
        continue;
      }
      double trial_cost = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double r = residualAndGradient(trial, points[i], nullptr);
        trial_cost += weights_scratch[i] * r * r;
      }
      if (trial_cost <= cost) {
        current = trial;
        lambda = std::max(lambda / 10.0, 1e-9);
        accepted = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted || delta.head<2>().norm() < 1e-7) break;
  }

  // Final weights, scale and covariance at the solution.
  h.setZero();
  double weighted_sq = 0.0;
  double weight_sum = 0.0;
  int inliers = 0;
  const double cut = options.tukey_c * sigma;
  for (std::size_t i = 0; i < n; ++i) {
    Vec5 j;
    const double r = residualAndGradient(current, points[i], &j);
    const double u = r / cut;
    const double w = std::abs(u) < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
    h.noalias() += w * j * j.transpose();
    weighted_sq += w * r * r;
    weight_sum += w;
    if (w > 0.0) ++inliers;
  }
  if (inliers < 6 || !(weight_sum > 5.0)) return FitStatus::kDiverged;
  const double variance = weighted_sq / (weight_sum - 5.0);
  const Eigen::LDLT<Mat5> ldlt(h);
  if (ldlt.info() != Eigen::Success) return FitStatus::kDiverged;
  const Mat5 covariance = variance * ldlt.solve(Mat5::Identity());
  out.ellipse = current;
  out.centre_covariance = covariance.topLeftCorner<2, 2>();
  out.rms_px = std::sqrt(weighted_sq / weight_sum);
  out.inliers = inliers;
  out.iterations = iteration;
  if (!std::isfinite(out.centre_covariance.sum()) || !std::isfinite(current.centre.sum())) {
    return FitStatus::kDiverged;
  }
  return FitStatus::kOk;
}

}  // namespace tt::detection
