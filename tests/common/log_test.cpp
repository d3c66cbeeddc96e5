#include "tt/core/log.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

TEST(Log, RateLimitAllowsOncePerIntervalAndCountsTheRest) {
  tt::log::RateLimit limit(100);
  EXPECT_TRUE(limit.allow(0));
  EXPECT_FALSE(limit.allow(10));
  EXPECT_FALSE(limit.allow(99));
  EXPECT_TRUE(limit.allow(100));
  EXPECT_EQ(limit.suppressed(), 2U);
  EXPECT_TRUE(limit.allow(1000));
  EXPECT_EQ(limit.suppressed(), 0U);
}

TEST(Log, SetupRejectsUnknownLevel) {
  EXPECT_THROW(tt::log::setup("test", "loud"), std::invalid_argument);
  EXPECT_NO_THROW(tt::log::setup("test", "warn"));
  EXPECT_NO_THROW(tt::log::setup("test", "info"));  // set up twice is fine
}
