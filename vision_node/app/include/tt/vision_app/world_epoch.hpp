// The world clock's origin on the capture clock. With `--source world`,
// vision_node stamps frames on its CLOCK_MONOTONIC (as with real cameras) and
// writes the capture-clock instant of world t = 0 to DIR/world_epoch_ns.txt:
// one decimal integer (ns) and a newline. A capture time c is then world
// time (c - epoch) / 1e9 s, which puts vision_node's and motion_node's logs
// (motion_node maps capture times onto its own clock) on world_sim's clock.
#pragma once

#include <string>

#include "tt/core/time.hpp"

namespace tt::vision_app {

inline constexpr const char* kWorldEpochFileName = "world_epoch_ns.txt";

/// Writes the file atomically (temporary file + rename), so a reader never
/// sees half a number; throws std::runtime_error naming the file.
void writeWorldEpoch(const std::string& path, Nanos epoch);
/// Reads it back; throws std::runtime_error naming the file and what is wrong.
Nanos readWorldEpoch(const std::string& path);

/// World time (s) of a capture-clock stamp.
constexpr double worldTimeOf(Nanos capture_time, Nanos epoch) noexcept {
  return toSeconds(capture_time - epoch);
}

}  // namespace tt::vision_app
