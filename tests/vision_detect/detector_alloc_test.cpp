// The per-frame path allocates nothing after construction and a warm-up.
#include <gtest/gtest.h>

#include "synthetic_disc.hpp"
#include "tt/detection/detector.hpp"
#include "tt/testing/alloc_counter.hpp"

namespace tt::detection {
namespace {

TEST(DetectorAllocation, DetectAllocatesNothing) {
  Detector detector(DetectorConfig{});
  testing::DiscSpec spec;
  spec.size = cv::Size(640, 480);
  spec.u = 300.3;
  spec.v = 200.7;
  spec.radius = 9.0;
  spec.blur_sigma = 1.0;
  spec.noise_sigma = 3.0;
  const cv::Mat img = testing::renderDisc(spec);
  const cv::Mat empty(480, 640, CV_8UC3, testing::kBackground);
  Detection d;
  const RoiHint hint{302.0, 199.0, 40.0, 9.0};
  ASSERT_EQ(detector.detect(img, nullptr, d), Status::kOk);  // warm-up
  tt::testing::AllocationScope scope;
  int found = 0;
  for (int i = 0; i < 20; ++i) {
    found += detector.detect(img, &hint, d) == Status::kOk ? 1 : 0;
    found += detector.detect(img, nullptr, d) == Status::kOk ? 1 : 0;
    found += detector.detect(empty, &hint, d) == Status::kOk ? 1 : 0;
  }
  EXPECT_EQ(scope.count(), 0U);
  EXPECT_EQ(found, 40);
}

}  // namespace
}  // namespace tt::detection
