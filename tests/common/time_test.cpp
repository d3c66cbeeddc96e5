#include "tt/core/time.hpp"

#include <gtest/gtest.h>

TEST(Time, MonotonicNeverGoesBackwardsAndSleepUntilWaits) {
  const tt::Nanos t0 = tt::monotonicNow();
  tt::sleepUntil(t0 + 2 * tt::kNanosPerMilli);
  const tt::Nanos t1 = tt::monotonicNow();
  EXPECT_GE(t1 - t0, 2 * tt::kNanosPerMilli);
}

TEST(Time, ConversionsRoundTrip) {
  EXPECT_EQ(tt::fromSeconds(1.5), 1'500'000'000);
  EXPECT_DOUBLE_EQ(tt::toSeconds(250'000'000), 0.25);
  EXPECT_EQ(tt::fromMillis(3.0), 3'000'000);
  EXPECT_EQ(tt::fromMicros(150.0), 150'000);
}

TEST(Time, ManualAndOffsetClocks) {
  tt::ManualClock manual(100);
  manual.advance(50);
  EXPECT_EQ(manual.now(), 150);
  manual.set(7);
  EXPECT_EQ(manual.now(), 7);

  tt::OffsetClock shifted(5 * tt::kNanosPerSecond);
  const tt::Nanos diff = shifted.now() - tt::monotonicNow();
  EXPECT_NEAR(static_cast<double>(diff), 5e9, 1e7);
}
