// tt::SplitMix64 against the reference sequence of Vigna's splitmix64.c, and
// the moments of its uniform and Gaussian draws.
#include "tt/core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tt {
namespace {

TEST(SplitMix64, SeedZeroGivesTheReferenceSequence) {
  SplitMix64 rng(0);
  EXPECT_EQ(rng.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(rng.next(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(rng.next(), 0x06C45D188009454FULL);
  EXPECT_EQ(rng.next(), 0xF88BB8A8724C81ECULL);
  static_assert(SplitMix64(0).next() == 0xE220A8397B1DCDAFULL);
  // The mix alone is the output function of state k * gamma.
  EXPECT_EQ(splitMix64Mix(SplitMix64::kGamma), 0xE220A8397B1DCDAFULL);
}

TEST(SplitMix64, UniformAndGaussianHaveTheirMoments) {
  SplitMix64 rng(42);
  constexpr int kN = 200000;
  double sum = 0, sum2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    sum2 += u * u;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  // Mean 1/2, variance 1/12; 5 standard errors.
  EXPECT_NEAR(sum / kN, 0.5, 5 * std::sqrt(1.0 / 12 / kN));
  EXPECT_NEAR(sum2 / kN - (sum / kN) * (sum / kN), 1.0 / 12, 5e-3);
  for (int i = 0; i < 1000; ++i) {
    const double x = rng.uniform(-2.0, 3.0);
    EXPECT_GE(x, -2.0);
    EXPECT_LT(x, 3.0);
  }
  double g = 0, g2 = 0, g4 = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.gaussian();
    g += x;
    g2 += x * x;
    g4 += x * x * x * x;
  }
  EXPECT_NEAR(g / kN, 0.0, 5 / std::sqrt(kN));
  EXPECT_NEAR(g2 / kN, 1.0, 5 * std::sqrt(2.0 / kN));
  EXPECT_NEAR(g4 / kN, 3.0, 5 * std::sqrt(96.0 / kN));  // the kurtosis of a normal
}

TEST(SplitMix64, SameSeedSameStreamOtherSeedOther) {
  SplitMix64 a(7), b(7), c(8);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

}  // namespace
}  // namespace tt
