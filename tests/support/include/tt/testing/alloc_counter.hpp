// Counts heap allocations made through the global operator new, for tests
// that prove a hot path (servo cycle, CLIK step, per-frame vision, per-message
// link) allocates nothing. Linking tt_alloc_counter replaces the global
// operator new/delete of that test binary.
//
//   tt::testing::AllocationScope scope;
//   hotPath();
//   EXPECT_EQ(scope.count(), 0U);
#pragma once

#include <cstdint>

namespace tt::testing {

/// Allocations made by the calling thread since it started.
std::uint64_t threadAllocationCount() noexcept;

/// Allocations made by the calling thread during the scope's life.
class AllocationScope {
 public:
  AllocationScope() noexcept : start_(threadAllocationCount()) {}
  [[nodiscard]] std::uint64_t count() const noexcept { return threadAllocationCount() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace tt::testing
