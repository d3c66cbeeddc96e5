// PairAssembler's steady state allocates nothing: no operator new, and the
// image buffers (which OpenCV allocates with malloc, invisible to the
// counter) circulate: no new buffer address appears after warm-up.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "tt/capture/pair_assembler.hpp"
#include "tt/testing/alloc_counter.hpp"

namespace tt::capture {
namespace {

using camera::Side;
constexpr Nanos kPeriod = 8'000'000;

TEST(PairAssemblerTest, SteadyStateDoesNotAllocate) {
  PairAssembler assembler(PairingSettings{PairingMode::kTimestamp, fromMillis(1.0), 4});
  StereoPair pair;
  Frame frame;
  // Warm up: let the buffers of the pool, the frame and the pair all exist.
  std::uint64_t i = 0;
  for (; i < 10; ++i) {
    for (Side side : {Side::kLeft, Side::kRight}) {
      frame.side = side;
      frame.frame_id = i;
      frame.capture_time = static_cast<Nanos>(i) * kPeriod;
      frame.image.create(4, 4, CV_8UC3);
      assembler.push(frame, pair);
    }
  }
  // Fixed storage: recording the addresses must not allocate either.
  std::array<const unsigned char*, 64> buffers{};
  std::size_t distinct = 0;
  testing::AllocationScope scope;
  for (; i < 200; ++i) {
    for (Side side : {Side::kLeft, Side::kRight}) {
      frame.side = side;
      frame.frame_id = i;
      frame.capture_time = static_cast<Nanos>(i) * kPeriod;
      frame.image.create(4, 4, CV_8UC3);  // a no-op when the buffer fits
      // The buffer the caller is handed back.
      if (std::find(buffers.begin(), buffers.begin() + static_cast<std::ptrdiff_t>(distinct),
                    frame.image.data) == buffers.begin() + static_cast<std::ptrdiff_t>(distinct) &&
          distinct < buffers.size()) {
        buffers[distinct++] = frame.image.data;
      }
      assembler.push(frame, pair);
    }
  }
  const std::uint64_t allocations = scope.count();
  EXPECT_EQ(allocations, 0U);
  // A fixed pool circulates: the frame's, the pair's two and the slots'.
  EXPECT_LE(distinct, 3U + 2U * 4U);
  EXPECT_EQ(assembler.stats().pairs, 200U);
}

}  // namespace
}  // namespace tt::capture
