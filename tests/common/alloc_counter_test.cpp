#include "tt/testing/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

TEST(AllocCounter, CountsAllocationsOfThisThreadOnly) {
  tt::testing::AllocationScope none;
  int x = 3;
  x += 1;
  EXPECT_EQ(none.count(), 0U);
  EXPECT_EQ(x, 4);

  tt::testing::AllocationScope some;
  auto p = std::make_unique<int>(5);
  std::vector<double> v(100);
  EXPECT_EQ(some.count(), 2U);
  EXPECT_EQ(*p + static_cast<int>(v.size()), 105);
}
