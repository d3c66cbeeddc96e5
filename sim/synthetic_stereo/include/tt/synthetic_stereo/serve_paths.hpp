// Ball paths for the synthetic source from tt_ball's serve generator: each
// serve simulated (drag, Magnus, bounce) at 2 kHz until it passes the robot's
// end of the table, hits the net or falls below the table.
#pragma once

#include <cstdint>
#include <vector>

#include "tt/ball/serve.hpp"
#include "tt/synthetic_stereo/ball_path.hpp"

namespace tt::synthetic_stereo {

struct ServeSchedule {
  int serves = 1;
  std::uint64_t seed = 1;
  double lead_in_s = 0.2;  ///< empty table before the first serve
  double gap_s = 0.3;      ///< empty table between serves
  double end_x = 1.7;      ///< stop a path when the ball passes this x (m)
  double max_flight_s = 1.5;
};

/// The serves placed one after another on the session axis; `duration_s`
/// receives the session length (last serve end + gap). Throws
/// tt::ball::ServeError when the generator finds no valid serve.
std::vector<ScheduledPath> makeServePaths(const ball::BallModel& model,
                                          const ball::ServeRange& range,
                                          const ServeSchedule& schedule, double& duration_s);

}  // namespace tt::synthetic_stereo
