// The serves of one simulated rally: each drawn by common/ball's generator
// from its own seed (derived from the world seed and the serve index), so a
// serve never changes when the count does, and launched on a fixed schedule.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "tt/ball/trajectory.hpp"
#include "tt/world/world_config.hpp"

namespace tt::world {

struct PlannedServe {
  int index = 0;
  std::uint64_t seed = 0;      ///< the generator seed of this serve
  tt::ball::BallState launch;  ///< at launch; launch.t on the world clock (s)
  /// The true ball where it crosses the stroke plane after its bounce.
  tt::ball::BallState at_stroke_plane;
};

/// The generator seed of serve `index` (SplitMix64 of seed and index).
std::uint64_t serveSeed(std::uint64_t world_seed, int index) noexcept;

/// Serve `index` launched at index * serve_interval_s. Throws
/// tt::ball::ServeError if the ranges admit no valid serve.
PlannedServe planServe(const WorldConfig& config, int index);

/// All config.serve_count serves.
std::vector<PlannedServe> planServes(const WorldConfig& config);

/// The true ball at the stroke plane after one bounce, or nothing if the
/// flight ends (net, floor) before it.
std::optional<tt::ball::BallState> strokePlaneCrossing(const tt::ball::BallModel& model,
                                                       const tt::ball::BallState& launch,
                                                       double stroke_plane_x);

}  // namespace tt::world
