// Logging: spdlog set up once per process. Hot paths (servo cycle, per frame,
// per message) never log; they count, and a RateLimit lets a slow path report
// a burst of identical problems once per interval.
#pragma once

#include <spdlog/spdlog.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "tt/core/time.hpp"

namespace tt::log {

/// Sets the default logger's name (shown in every line) and level
/// ("trace", "debug", "info", "warn", "error", "off"). Throws
/// std::invalid_argument on an unknown level.
void setup(std::string_view node_name, std::string_view level = "info");

/// Allows one event per interval; counts the ones it suppressed so the next
/// allowed line can say how many were folded into it.
class RateLimit {
 public:
  explicit RateLimit(Nanos interval = kNanosPerSecond) noexcept : interval_(interval) {}

  /// True if the caller may log now; `suppressed()` then holds how many
  /// events were swallowed since the previous allowed one.
  bool allow(Nanos now) noexcept {
    if (last_ != kNever && now - last_ < interval_) {
      ++pending_;
      return false;
    }
    last_ = now;
    suppressed_ = pending_;
    pending_ = 0;
    return true;
  }
  [[nodiscard]] std::uint64_t suppressed() const noexcept { return suppressed_; }

 private:
  static constexpr Nanos kNever = INT64_MIN;
  Nanos interval_;
  Nanos last_ = kNever;
  std::uint64_t pending_ = 0;
  std::uint64_t suppressed_ = 0;
};

}  // namespace tt::log
