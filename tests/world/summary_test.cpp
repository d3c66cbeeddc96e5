// The rally summary's arithmetic: counts, rates and order statistics.
#include <gtest/gtest.h>

#include <cmath>

#include "tt/world/rally_summary.hpp"

namespace {

using tt::world::Contact;
using tt::world::ReturnFlight;
using tt::world::ReturnResult;
using tt::world::ServeOutcome;

ServeOutcome outcome(int serve, bool reachable, std::optional<double> offset,
                     std::optional<ReturnResult> ret, double landing_error = 0.0) {
  ServeOutcome o;
  o.serve = serve;
  o.reachable = reachable;
  o.has_feedback = true;
  if (offset) {
    Contact c;
    c.offset = *offset;
    c.on_face = true;
    o.contact.hit = c;
  }
  if (ret) {
    ReturnFlight r;
    r.result = *ret;
    r.landing_error = landing_error;
    o.ret = r;
  }
  return o;
}

}  // namespace

TEST(Quantiles, MedianOfOddEvenAndEmpty) {
  EXPECT_DOUBLE_EQ(tt::world::median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(tt::world::median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(tt::world::median({7.0}), 7.0);
  EXPECT_TRUE(std::isnan(tt::world::median({})));
  // Linear interpolation between order statistics (numpy's default).
  EXPECT_NEAR(tt::world::quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9), 9.1, 1e-12);
  EXPECT_DOUBLE_EQ(tt::world::quantile({5.0, 1.0}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(tt::world::quantile({5.0, 1.0}, 1.0), 5.0);
}

TEST(RallySummary, CountsRatesAndErrors) {
  const std::vector<ServeOutcome> outcomes{
      outcome(0, true, 0.004, ReturnResult::kOpponentHalf, 0.10),
      outcome(1, true, 0.002, ReturnResult::kOpponentHalf, 0.30),
      outcome(2, true, 0.012, ReturnResult::kNet),
      outcome(3, true, std::nullopt, std::nullopt),                 // reachable, missed
      outcome(4, false, 0.050, ReturnResult::kOpponentHalf, 0.20),  // unreachable but hit
      outcome(5, false, std::nullopt, std::nullopt),
  };
  const auto s = tt::world::summarize(outcomes);
  EXPECT_EQ(s.serves, 6);
  EXPECT_EQ(s.with_feedback, 6);
  EXPECT_EQ(s.reachable, 4);
  EXPECT_EQ(s.hit, 4);
  EXPECT_EQ(s.hit_reachable, 3);
  EXPECT_EQ(s.returned, 3);
  EXPECT_EQ(s.returned_reachable, 2);
  EXPECT_DOUBLE_EQ(s.return_rate_reachable, 0.5);
  EXPECT_DOUBLE_EQ(s.landing_error_median, 0.20);     // of 0.10, 0.30, 0.20
  EXPECT_DOUBLE_EQ(s.intercept_error_median, 0.008);  // of 0.004, 0.002, 0.012, 0.050
  EXPECT_NEAR(s.intercept_error_p90, 0.012 + 0.7 * (0.050 - 0.012), 1e-12);

  const std::string text = tt::world::formatSummary(s);
  EXPECT_NE(text.find("2 of the reachable:  50.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("median  200.0 mm"), std::string::npos) << text;
  EXPECT_NE(text.find("median    8.0 mm"), std::string::npos) << text;
}

TEST(RallySummary, NoReachableServesGivesNaNRate) {
  const auto s = tt::world::summarize({outcome(0, false, std::nullopt, std::nullopt)});
  EXPECT_EQ(s.reachable, 0);
  EXPECT_TRUE(std::isnan(s.return_rate_reachable));
  EXPECT_TRUE(std::isnan(s.landing_error_median));
}
