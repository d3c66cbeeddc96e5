#include "tt/geometry/euler_zyz.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace tt::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

Vector3 randomEuler(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> beta(0.05, kPi - 0.05);
  return {angle(rng), beta(rng), angle(rng)};
}

TEST(EulerZyz, MatchesEigenAngleAxisComposition) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Vector3 e = randomEuler(rng);
    const Matrix3 eigen =
        (Eigen::AngleAxisd(e.x(), Vector3::UnitZ()) * Eigen::AngleAxisd(e.y(), Vector3::UnitY()) *
         Eigen::AngleAxisd(e.z(), Vector3::UnitZ()))
            .toRotationMatrix();
    EXPECT_LT((rotationFromZyz(e) - eigen).norm(), 1e-14);
  }
}

TEST(EulerZyz, RoundTripAwayFromSingularity) {
  std::mt19937 rng(11);
  for (int i = 0; i < 500; ++i) {
    const Vector3 e = randomEuler(rng);
    Vector3 back;
    ASSERT_EQ(zyzFromRotation(rotationFromZyz(e), back), EulerStatus::Ok);
    EXPECT_LT((back - e).norm(), 1e-12) << e.transpose();
  }
}

TEST(EulerZyz, SingularRotationsAreReportedAndReproduceTheMatrix) {
  for (const double beta : {0.0, kPi}) {
    for (const double alpha : {-2.0, 0.3, 1.2}) {
      const Vector3 e{alpha, beta, 0.7};
      const Matrix3 r = rotationFromZyz(e);
      Vector3 back;
      EXPECT_EQ(zyzFromRotation(r, back), EulerStatus::Singular);
      EXPECT_TRUE(back.allFinite());
      EXPECT_LT((rotationFromZyz(back) - r).norm(), 1e-12);
      Vector3 near_back;
      EXPECT_EQ(zyzFromRotationNear(r, e, near_back), EulerStatus::Singular);
      EXPECT_NEAR(near_back.x(), alpha, 1e-12);  // keeps the hinted alpha
      EXPECT_LT((rotationFromZyz(near_back) - r).norm(), 1e-12);
    }
  }
}

TEST(EulerZyz, NearestBranchFollowsTheHintAcrossPi) {
  // The paper's loop stroke gamma is close to -pi: a slightly rotated pose must
  // not jump to +pi.
  const Vector3 loop{0.0149, 2.1323, -3.0552};
  const Vector3 moved = loop + Vector3{0.0, 0.0, -0.2};  // gamma = -3.2552 < -pi
  Vector3 back;
  ASSERT_EQ(zyzFromRotationNear(rotationFromZyz(moved), loop, back), EulerStatus::Ok);
  EXPECT_LT((back - moved).norm(), 1e-12);
  // The other beta branch describes the same rotation and is chosen when closer.
  const Vector3 other{loop.x() + kPi, -loop.y(), loop.z() + kPi};
  ASSERT_EQ(zyzFromRotationNear(rotationFromZyz(loop), other, back), EulerStatus::Ok);
  EXPECT_LT((back - other).norm(), 1e-12);
}

// omega from finite differences of R(e(t)): skew(omega) = Rdot R^T.
Vector3 numericOmega(const Vector3& e, const Vector3& rates) {
  constexpr double h = 1e-6;
  const Matrix3 rp = rotationFromZyz(e + h * rates);
  const Matrix3 rm = rotationFromZyz(e - h * rates);
  const Matrix3 w = (rp - rm) / (2 * h) * rotationFromZyz(e).transpose();
  return {0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)), 0.5 * (w(1, 0) - w(0, 1))};
}

TEST(EulerZyzRates, RateMatrixMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> rate(-5.0, 5.0);
  for (int i = 0; i < 300; ++i) {
    const Vector3 e = randomEuler(rng);
    const Vector3 rates{rate(rng), rate(rng), rate(rng)};
    EXPECT_LT((angularVelocityFromZyzRates(e, rates) - numericOmega(e, rates)).norm(), 1e-7);
  }
}

TEST(EulerZyzRates, InverseMapRoundTrips) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> w(-5.0, 5.0);
  for (int i = 0; i < 300; ++i) {
    const Vector3 e = randomEuler(rng);
    const Vector3 omega{w(rng), w(rng), w(rng)};
    Vector3 rates;
    ASSERT_EQ(zyzRatesFromAngularVelocity(e, omega, rates), EulerStatus::Ok);
    EXPECT_LT((zyzRateMatrix(e) * rates - omega).norm(), 1e-10);
    EXPECT_LT((rates - zyzRateMatrix(e).inverse() * omega).norm(), 1e-8);
  }
}

TEST(EulerZyzRates, DeterminantIsMinusSinBeta) {
  const Vector3 e{0.4, 1.1, -0.3};
  EXPECT_NEAR(zyzRateMatrix(e).determinant(), -std::sin(e.y()), 1e-14);
}

TEST(EulerZyzRates, SingularMapGivesLeastSquaresWithoutNaN) {
  for (const double beta : {0.0, kPi}) {
    const Vector3 e{0.8, beta, -0.2};
    const Vector3 omega{1.0, -2.0, 3.0};
    Vector3 rates;
    EXPECT_EQ(zyzRatesFromAngularVelocity(e, omega, rates), EulerStatus::Singular);
    ASSERT_TRUE(rates.allFinite());
    // The residual is exactly the omega component along the lost axis.
    const Vector3 lost{std::cos(e.x()), std::sin(e.x()), 0.0};
    const Vector3 residual = omega - zyzRateMatrix(e) * rates;
    EXPECT_LT((residual - lost * lost.dot(omega)).norm(), 1e-12);
    // Minimum norm among exact least-squares solutions: alpha_dot = +-gamma_dot.
    EXPECT_NEAR(std::abs(rates.x()), std::abs(rates.z()), 1e-12);
  }
}

TEST(EulerZyzRates, RateMatrixDerivativeMatchesFiniteDifferences) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> rate(-3.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const Vector3 e = randomEuler(rng);
    const Vector3 rates{rate(rng), rate(rng), rate(rng)};
    constexpr double h = 1e-6;
    const Matrix3 numeric = (zyzRateMatrix(e + h * rates) - zyzRateMatrix(e - h * rates)) / (2 * h);
    EXPECT_LT((zyzRateMatrixDerivative(e, rates) - numeric).norm(), 1e-8);
  }
}

}  // namespace
}  // namespace tt::geometry
