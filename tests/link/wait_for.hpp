// Polls a condition of the link tests (a connection up, messages delivered)
// until it holds or `seconds` pass.
#pragma once

#include <chrono>
#include <thread>

#include "tt/core/time.hpp"

namespace tt::testing {

template <typename Pred>
bool waitFor(Pred pred, double seconds = 10.0) {
  const Nanos until = tt::monotonicNow() + tt::fromSeconds(seconds);
  while (!pred()) {
    if (tt::monotonicNow() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace tt::testing
