// Scores one serve from the logs: its true flight (from the launch state),
// the racket path (FK of the drive feedback of its time window), the contact
// and, after a hit, where the return lands.
#pragma once

#include <limits>
#include <vector>

#include "tt/kinematics/arm_model.hpp"
#include "tt/world/racket_track.hpp"
#include "tt/world/rally_summary.hpp"
#include "tt/world/serve_plan.hpp"
#include "tt/world/world_config.hpp"

namespace tt::world {

/// `joints` is the whole feedback log; the serve's window is
/// [launch, launch + serve_interval_s).
ServeOutcome scoreServe(const WorldConfig& config, const tt::kinematics::ArmModel& arm,
                        const PlannedServe& serve, const std::vector<JointSample>& joints);

}  // namespace tt::world
