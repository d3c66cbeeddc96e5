// The feedback row's way off the servo thread allocates nothing: push() on
// the servo thread, and the run loop's pop() + CSV formatting.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>

#include "tt/motion_app/csv_log.hpp"
#include "tt/motion_app/spsc_ring.hpp"
#include "tt/testing/alloc_counter.hpp"

namespace {
struct Row {
  std::int64_t t;
  std::array<double, 7> q;
};
}  // namespace

TEST(MotionLogsAllocation, PushPopAndRowFormattingAllocateNothing) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("tt_motion_logs_alloc_" + std::to_string(::getpid()) + ".csv");
  tt::motion_app::SpscRing<Row> ring(128);
  tt::motion_app::CsvLog log(path.string(), "t_ns,q1,q2,q3,q4,q5,q6,q7");
  std::uint64_t allocations = 0;
  {
    tt::testing::AllocationScope scope;
    for (std::int64_t i = 0; i < 10000; ++i) {
      Row row{i * 3'000'000, {}};
      row.q[0] = 0.001 * static_cast<double>(i);
      ring.push(row);
      if (i % 64 == 63) {
        Row out{};
        while (ring.pop(out)) {
          log.append("{}", out.t);
          for (double q : out.q) log.append(",{:.7f}", q);
          log.endRow();
        }
      }
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0U);
  EXPECT_EQ(log.rows(), 9984U);  // the last partial batch stays in the ring
  EXPECT_EQ(ring.dropped(), 0U);
  std::filesystem::remove(path);
}
