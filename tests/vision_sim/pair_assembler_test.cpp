// PairAssembler: pairs by id and by time, counts unpaired and late frames,
// and recycles image buffers without allocating.
#include "tt/capture/pair_assembler.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace tt::capture {
namespace {

using camera::Side;

Frame makeFrame(Side side, std::uint64_t id, Nanos time) {
  Frame f;
  f.side = side;
  f.frame_id = id;
  f.capture_time = time;
  f.image = cv::Mat(4, 4, CV_8UC3, cv::Scalar(static_cast<double>(id % 250), 0, 0));
  return f;
}

constexpr Nanos kPeriod = 8'000'000;

TEST(PairAssemblerTest, PairsInterleavedFramesByTime) {
  PairAssembler assembler(PairingSettings{PairingMode::kTimestamp, fromMillis(1.0), 4});
  StereoPair pair;
  int pairs = 0;
  for (std::uint64_t i = 0; i < 20; ++i) {
    Frame left = makeFrame(Side::kLeft, i, static_cast<Nanos>(i) * kPeriod + 30'000);
    Frame right = makeFrame(Side::kRight, i, static_cast<Nanos>(i) * kPeriod - 20'000);
    EXPECT_FALSE(assembler.push(left, pair));
    ASSERT_TRUE(assembler.push(right, pair));
    EXPECT_EQ(pair.left.frame_id, i);
    EXPECT_EQ(pair.right.frame_id, i);
    EXPECT_EQ(pair.capture_time, static_cast<Nanos>(i) * kPeriod + 5'000);
    EXPECT_EQ(pair.left.image.at<cv::Vec3b>(0, 0)[0], i % 250);
    ++pairs;
  }
  EXPECT_EQ(assembler.stats().pairs, 20U);
  EXPECT_EQ(assembler.stats().unpaired[0] + assembler.stats().unpaired[1], 0U);
  EXPECT_EQ(pairs, 20);
}

TEST(PairAssemblerTest, DroppedFramesAreCountedAsUnpaired) {
  PairAssembler assembler(PairingSettings{PairingMode::kTimestamp, fromMillis(1.0), 4});
  StereoPair pair;
  // Right frame 1 and left frame 3 are lost.
  std::vector<Frame> stream;
  for (std::uint64_t i = 0; i < 6; ++i) {
    if (i != 3) {
      stream.push_back(makeFrame(Side::kLeft, i, static_cast<Nanos>(i) * kPeriod));
    }
    if (i != 1) {
      stream.push_back(makeFrame(Side::kRight, i, static_cast<Nanos>(i) * kPeriod + 100));
    }
  }
  std::vector<std::uint64_t> paired;
  for (Frame& f : stream) {
    if (assembler.push(f, pair)) {
      paired.push_back(pair.frame_id);
    }
  }
  assembler.flush();
  EXPECT_EQ(paired, (std::vector<std::uint64_t>{0, 2, 4, 5}));
  EXPECT_EQ(assembler.stats().unpaired[0], 1U);  // left 1
  EXPECT_EQ(assembler.stats().unpaired[1], 1U);  // right 3
  EXPECT_EQ(assembler.stats().late[0] + assembler.stats().late[1], 0U);
  EXPECT_EQ(assembler.stats().frames_in, 10U);
}

TEST(PairAssemblerTest, LateFramesAreDroppedAndCounted) {
  PairAssembler assembler(PairingSettings{PairingMode::kTimestamp, fromMillis(1.0), 4});
  StereoPair pair;
  Frame l0 = makeFrame(Side::kLeft, 0, 0);
  Frame l1 = makeFrame(Side::kLeft, 1, kPeriod);
  Frame r1 = makeFrame(Side::kRight, 1, kPeriod);
  Frame r0 = makeFrame(Side::kRight, 0, 0);  // arrives after pair 1: late
  EXPECT_FALSE(assembler.push(l0, pair));
  EXPECT_FALSE(assembler.push(l1, pair));
  EXPECT_TRUE(assembler.push(r1, pair));
  EXPECT_EQ(pair.frame_id, 1U);
  EXPECT_EQ(assembler.stats().unpaired[0], 1U);  // l0 lost its chance
  EXPECT_FALSE(assembler.push(r0, pair));
  EXPECT_EQ(assembler.stats().late[1], 1U);
  EXPECT_EQ(assembler.pending(Side::kLeft), 0U);
  EXPECT_EQ(assembler.pending(Side::kRight), 0U);
}

TEST(PairAssemblerTest, FramesOutsideToleranceDoNotPair) {
  PairAssembler assembler(PairingSettings{PairingMode::kTimestamp, fromMillis(1.0), 2});
  StereoPair pair;
  Frame l = makeFrame(Side::kLeft, 0, 0);
  Frame r = makeFrame(Side::kRight, 0, fromMillis(1.5));
  EXPECT_FALSE(assembler.push(l, pair));
  EXPECT_FALSE(assembler.push(r, pair));
  // The queue holds max_pending per side; overflow drops the oldest.
  for (std::uint64_t i = 1; i <= 3; ++i) {
    Frame more = makeFrame(Side::kLeft, i, static_cast<Nanos>(i) * kPeriod);
    EXPECT_FALSE(assembler.push(more, pair));
  }
  EXPECT_EQ(assembler.pending(Side::kLeft), 2U);
  EXPECT_EQ(assembler.stats().unpaired[0], 2U);
  EXPECT_EQ(assembler.stats().pairs, 0U);
}

TEST(PairAssemblerTest, FrameIdModeIgnoresTimestamps) {
  PairAssembler assembler(PairingSettings{PairingMode::kFrameId, 0, 4});
  StereoPair pair;
  Frame l = makeFrame(Side::kLeft, 7, 0);
  Frame r = makeFrame(Side::kRight, 7, fromMillis(3.0));
  EXPECT_FALSE(assembler.push(l, pair));
  EXPECT_TRUE(assembler.push(r, pair));
  EXPECT_EQ(pair.frame_id, 7U);
  Frame stale = makeFrame(Side::kLeft, 7, fromMillis(9.0));
  EXPECT_FALSE(assembler.push(stale, pair));
  EXPECT_EQ(assembler.stats().late[0], 1U);
}

TEST(PairAssemblerTest, RandomDropsAndReorderingAccountForEveryFrame) {
  std::mt19937 rng(5);
  std::bernoulli_distribution drop(0.1);
  std::bernoulli_distribution swap_order(0.5);
  PairAssembler assembler(PairingSettings{PairingMode::kTimestamp, fromMillis(1.0), 4});
  StereoPair pair;
  std::uint64_t expected_pairs = 0;
  std::uint64_t delivered = 0;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const bool drop_left = drop(rng);
    const bool drop_right = drop(rng);
    expected_pairs += (!drop_left && !drop_right) ? 1 : 0;
    Frame l = makeFrame(Side::kLeft, i, static_cast<Nanos>(i) * kPeriod + 200);
    Frame r = makeFrame(Side::kRight, i, static_cast<Nanos>(i) * kPeriod);
    const bool right_first = swap_order(rng);
    for (int n = 0; n < 2; ++n) {
      const bool is_left = (n == 0) != right_first;
      if (is_left ? drop_left : drop_right) {
        continue;
      }
      ++delivered;
      if (assembler.push(is_left ? l : r, pair)) {
        EXPECT_EQ(pair.left.frame_id, pair.right.frame_id);
      }
    }
  }
  assembler.flush();
  const PairingStats& st = assembler.stats();
  EXPECT_EQ(st.pairs, expected_pairs);
  EXPECT_EQ(st.frames_in, delivered);
  EXPECT_EQ(2 * st.pairs + st.unpaired[0] + st.unpaired[1] + st.late[0] + st.late[1], delivered);
}

TEST(PairAssemblerTest, InvalidSettingsAreRejected) {
  EXPECT_THROW(PairAssembler(PairingSettings{PairingMode::kTimestamp, -1, 4}),
               std::invalid_argument);
  EXPECT_THROW(PairAssembler(PairingSettings{PairingMode::kTimestamp, 0, 0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace tt::capture
