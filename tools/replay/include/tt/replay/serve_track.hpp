// A generated serve as a track: the true ball positions of one serve from
// tt_ball's generator, sampled at the cameras' rate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tt/link/track_file.hpp"

namespace tt::replay {

struct ServeTrackOptions {
  std::string ball_config_path = "config/ball.yaml";
  std::uint64_t seed = 1;
  double rate_hz = 125.0;   ///< the vision rate
  double duration_s = 1.5;  ///< sampling stops earlier at the floor or the net
};

/// Samples (sequence from 1, capture time from 0 s) of one serve; throws on a
/// bad config or when no serve can be generated.
std::vector<link::TrackSample> generateServeTrack(const ServeTrackOptions& options);

}  // namespace tt::replay
