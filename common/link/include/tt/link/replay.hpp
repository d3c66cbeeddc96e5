// Streams a track (recorded or CSV or generated) through a Producer at the
// original timing, a speed factor, or as fast as the link takes it.
#pragma once

#include <atomic>
#include <cstdint>
#include <ostream>
#include <vector>

#include "tt/core/time.hpp"
#include "tt/link/producer.hpp"
#include "tt/link/track_file.hpp"

namespace tt::link {

struct ReplayOptions {
  double speed = 1.0;  ///< time scale (2: twice as fast); ignored when as_fast_as_possible
  bool as_fast_as_possible = false;
  int loops = 1;        ///< passes over the track (sequence numbers keep increasing)
  int print_every = 0;  ///< print every Nth sent observation; 0: none
  Nanos wait_ready = 10 * kNanosPerSecond;  ///< for the connection, before and during the stream
};

struct ReplayResult {
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;  ///< not ready or buffer full (real-time modes only)
  bool connected = true;      ///< false if the producer never became ready in time
  double elapsed_s = 0.0;
};

/// Capture times are re-stamped in `clock` (the producer's): original timing
/// keeps the track's intervals divided by speed; as fast as possible stamps
/// the send time. Blocks until done or *stop becomes true.
ReplayResult streamTrack(Producer& producer, const Clock& clock,
                         const std::vector<TrackSample>& track, const ReplayOptions& options,
                         std::ostream* progress = nullptr, const std::atomic<bool>* stop = nullptr);

/// Waits until the producer has written everything queued (or timeout).
bool waitUntilFlushed(const Producer& producer, Nanos timeout);

}  // namespace tt::link
