#include "tt/detection/ellipse_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace tt::detection {
namespace {

struct TrueEllipse {
  double cx, cy, a, b, theta;
};

std::vector<Eigen::Vector2d> pointsOn(const TrueEllipse& e, int n, double noise, unsigned seed,
                                      double arc = 2.0 * std::numbers::pi) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < n; ++i) {
    const double t = arc * i / n;
    const double x = e.a * std::cos(t), y = e.b * std::sin(t);
    pts.emplace_back(e.cx + x * std::cos(e.theta) - y * std::sin(e.theta) + gauss(rng),
                     e.cy + x * std::sin(e.theta) + y * std::cos(e.theta) + gauss(rng));
  }
  return pts;
}

TEST(EllipseFit, AlgebraicRecoversExactEllipse) {
  const TrueEllipse t{312.4, 207.9, 14.0, 9.0, 0.6};
  const auto pts = pointsOn(t, 40, 0.0, 1);
  Ellipse e;
  ASSERT_EQ(fitEllipseAlgebraic(pts, e), FitStatus::kOk);
  EXPECT_NEAR(e.centre.x(), t.cx, 1e-8);
  EXPECT_NEAR(e.centre.y(), t.cy, 1e-8);
  EXPECT_NEAR(e.semiMajor(), t.a, 1e-8);
  EXPECT_NEAR(e.semiMinor(), t.b, 1e-8);
  EXPECT_NEAR(e.angle(), t.theta, 1e-8);
}

// The OpenCV 4.6 fault of DESIGN.md: near-circular contours with > 100
// points. Ours must stay exact there.
TEST(EllipseFit, AlgebraicExactOnLargeNearCircle) {
  const TrueEllipse t{100.25, 80.75, 20.0, 19.98, 0.3};
  const auto pts = pointsOn(t, 400, 0.0, 2);
  Ellipse e;
  ASSERT_EQ(fitEllipseAlgebraic(pts, e), FitStatus::kOk);
  EXPECT_NEAR(e.centre.x(), t.cx, 1e-7);
  EXPECT_NEAR(e.centre.y(), t.cy, 1e-7);
  EXPECT_NEAR(e.semiMajor(), 20.0, 1e-7);
}

TEST(EllipseFit, RejectsDegenerateInput) {
  Ellipse e;
  std::vector<Eigen::Vector2d> few{{0, 0}, {1, 0}, {0, 1}};
  EXPECT_EQ(fitEllipseAlgebraic(few, e), FitStatus::kTooFewPoints);
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(i, 2.0 * i);
  EXPECT_NE(fitEllipseAlgebraic(line, e), FitStatus::kOk);
  std::vector<Eigen::Vector2d> same(20, Eigen::Vector2d(3, 3));
  EXPECT_NE(fitEllipseAlgebraic(same, e), FitStatus::kOk);
}

// Independent reference: OpenCV's fitEllipse on a small noisy contour (< 100
// points, where it is reliable) agrees with our geometric fit.
TEST(EllipseFit, AgreesWithOpenCvOnSmallNoisyContour) {
  const TrueEllipse t{50.3, 60.7, 12.0, 10.0, -0.4};
  const auto pts = pointsOn(t, 60, 0.05, 3);
  std::vector<cv::Point2f> cv_pts;
  for (const auto& p : pts)
    cv_pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  const cv::RotatedRect reference = cv::fitEllipse(cv_pts);
  Ellipse start;
  ASSERT_EQ(fitEllipseAlgebraic(pts, start), FitStatus::kOk);
  std::vector<double> w(pts.size()), r(pts.size());
  GeometricFitResult fit;
  ASSERT_EQ(refineEllipseGeometric(pts, start, {}, w, r, fit), FitStatus::kOk);
  EXPECT_NEAR(fit.ellipse.centre.x(), reference.center.x, 0.03);
  EXPECT_NEAR(fit.ellipse.centre.y(), reference.center.y, 0.03);
  EXPECT_NEAR(2.0 * fit.ellipse.semiMajor(), std::max(reference.size.width, reference.size.height),
              0.06);
  EXPECT_NEAR(fit.ellipse.centre.x(), t.cx, 0.05);
  EXPECT_NEAR(fit.ellipse.centre.y(), t.cy, 0.05);
}

TEST(EllipseFit, GeometricRejectsOutliersAndReportsHonestCovariance) {
  const TrueEllipse t{200.0, 150.0, 9.0, 9.0, 0.0};
  const double noise = 0.05;
  // Covariance check over many seeds: the empirical spread of the centre
  // matches the reported standard deviation within a factor of 1.5.
  double sum_sq = 0.0, sum_var = 0.0;
  constexpr int kTrials = 200;
  for (int s = 0; s < kTrials; ++s) {
    auto pts = pointsOn(t, 64, noise, 100 + s);
    // 8 gross outliers (an occluder) pushed 3 px inward.
    for (int i = 0; i < 8; ++i)
      pts[i] = {t.cx + (t.a - 3.0) * std::cos(2 * std::numbers::pi * i / 64),
                t.cy + (t.a - 3.0) * std::sin(2 * std::numbers::pi * i / 64)};
    std::vector<double> w(pts.size()), r(pts.size());
    GeometricFitResult fit;
    ASSERT_EQ(
        refineEllipseGeometric(pts, Ellipse::circle({t.cx + 1.0, t.cy - 0.5}, 8.0), {}, w, r, fit),
        FitStatus::kOk);
    EXPECT_EQ(fit.inliers, 56);
    sum_sq += (fit.ellipse.centre - Eigen::Vector2d(t.cx, t.cy)).squaredNorm() / 2.0;
    sum_var += fit.centre_covariance.trace() / 2.0;
  }
  const double empirical = std::sqrt(sum_sq / kTrials);
  const double reported = std::sqrt(sum_var / kTrials);
  EXPECT_LT(empirical, 0.02);
  EXPECT_GT(reported, empirical / 1.5);
  EXPECT_LT(reported, empirical * 1.5);
}

TEST(EllipseFit, SampsonDistanceMatchesOrthogonalDistanceForCircle) {
  const Ellipse c = Ellipse::circle({10.0, -4.0}, 5.0);
  for (double d : {-0.5, -0.1, 0.0, 0.1, 0.5}) {
    const Eigen::Vector2d p(10.0 + (5.0 + d) * std::cos(0.7), -4.0 + (5.0 + d) * std::sin(0.7));
    // G/|grad G| = ((5+d)^2/25 - 1) / (2 (5+d)/25) = d (10 + d) / (2 (5 + d)).
    EXPECT_NEAR(sampsonDistance(c, p), d * (10.0 + d) / (2.0 * (5.0 + d)), 1e-12);
  }
}

}  // namespace
}  // namespace tt::detection
