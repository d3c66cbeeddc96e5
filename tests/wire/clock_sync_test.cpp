// NTP-style offset arithmetic and the smallest-round-trip filter.
#include "tt/wire/clock_sync.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using tt::Nanos;
using tt::wire::ClockOffsetEstimator;
using tt::wire::ClockSyncSample;

// A ping at pinger time t1 with one-way delays d_out, d_back and answerer
// processing p, for an answerer clock = pinger clock + offset.
ClockSyncSample exchange(Nanos t1, Nanos offset, Nanos d_out, Nanos p, Nanos d_back) {
  return {t1, t1 + d_out + offset, t1 + d_out + p + offset, t1 + d_out + p + d_back};
}

TEST(ClockSync, SymmetricDelaysGiveTheExactOffset) {
  const auto s = exchange(1'000, 5'250'000'000, 40'000, 7'000, 40'000);
  EXPECT_EQ(tt::wire::offsetOf(s), 5'250'000'000);
  EXPECT_EQ(tt::wire::roundTripOf(s), 80'000);
  EXPECT_TRUE(tt::wire::plausible(s));
}

TEST(ClockSync, AsymmetryErrorIsHalfTheDifference) {
  // Closed form: error = (d_out - d_back) / 2, bounded by half the round trip.
  const auto s = exchange(0, -3'000'000'000, 100'000, 0, 20'000);
  EXPECT_EQ(tt::wire::offsetOf(s) - (-3'000'000'000), 40'000);
  EXPECT_LE(std::abs(tt::wire::offsetOf(s) + 3'000'000'000), tt::wire::roundTripOf(s) / 2);
}

TEST(ClockSync, ImplausibleSamplesAreRejected) {
  ClockOffsetEstimator est;
  EXPECT_FALSE(est.add({100, 0, 0, 50}));    // t4 < t1
  EXPECT_FALSE(est.add({0, 100, 50, 200}));  // t3 < t2
  EXPECT_FALSE(est.add({0, 0, 500, 100}));   // negative round trip
  // Hostile stamps whose differences overflow int64.
  EXPECT_FALSE(est.add({0, INT64_MIN, INT64_MAX, 10}));
  EXPECT_FALSE(est.add({INT64_MIN, INT64_MAX, INT64_MAX, INT64_MAX}));
  EXPECT_FALSE(est.valid());
  EXPECT_EQ(est.rejected(), 5U);
}

TEST(ClockSync, FilterPrefersSmallRoundTrips) {
  // Mostly queued (slow, asymmetric) samples and a few clean ones: the
  // estimate follows the clean ones.
  ClockOffsetEstimator est;
  const Nanos offset = 7'000'000'000;
  std::mt19937 rng(3);
  Nanos t = 0;
  for (int i = 0; i < 64; ++i) {
    t += 10'000'000;
    const bool clean = i % 4 == 0;
    const Nanos out = clean ? 30'000 : 30'000 + static_cast<Nanos>(rng() % 2'000'000);
    est.add(exchange(t, offset, out, 5'000, 30'000));
  }
  ASSERT_TRUE(est.valid());
  EXPECT_EQ(est.samples(), ClockOffsetEstimator::kWindow);
  EXPECT_EQ(est.bestRoundTrip(), 60'000);
  EXPECT_EQ(est.offset(), offset);
}

TEST(ClockSync, JitteredSamplesAverageWithinBound) {
  ClockOffsetEstimator est;
  const Nanos offset = -4'321'000'000;
  std::mt19937 rng(11);
  std::uniform_int_distribution<Nanos> delay(20'000, 220'000);
  Nanos t = 0;
  for (int i = 0; i < 200; ++i) {
    t += 5'000'000;
    est.add(exchange(t, offset, delay(rng), 3'000, delay(rng)));
  }
  EXPECT_LT(std::abs(est.offset() - offset), 100'000);
}

TEST(ClockSync, ToLocalTimeDetectsOverflow) {
  Nanos local = 0;
  EXPECT_TRUE(tt::wire::toLocalTime(10'000, 3'000, local));
  EXPECT_EQ(local, 7'000);
  EXPECT_FALSE(tt::wire::toLocalTime(INT64_MIN + 5, 10, local));
  EXPECT_FALSE(tt::wire::toLocalTime(INT64_MAX - 5, -10, local));
}

TEST(ClockSync, ResetForgetsSamples) {
  ClockOffsetEstimator est;
  est.add(exchange(0, 100, 10, 0, 10));
  ASSERT_TRUE(est.valid());
  est.reset();
  EXPECT_FALSE(est.valid());
  EXPECT_EQ(est.offset(), 0);
}

}  // namespace
