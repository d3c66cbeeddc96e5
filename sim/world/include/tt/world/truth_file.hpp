// The truth files world_sim writes (and its scoring and the synthetic cameras
// read). Plain CSV with a header line, world frame, SI units, times on the
// world clock in seconds (serve i launches at i * serve_interval_s):
//
//   serves.csv  serve,seed,t_s,x,y,z,vx,vy,vz,wx,wy,wz,plane_t_s,plane_x,plane_y,plane_z
//               one row per serve: the launch state (full precision, so the
//               flight can be re-simulated exactly) and the stroke-plane crossing
//   truth.csv   serve,t_s,x,y,z,vx,vy,vz,wx,wy,wz,bounces
//               the true ball every 1/truth_rate_hz s after each launch
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "tt/ball/trajectory.hpp"
#include "tt/world/serve_plan.hpp"
#include "tt/world/world_physics.hpp"

namespace tt::world {

/// Thrown for unreadable or malformed truth files; what() names file and line.
class TruthFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TruthSample {
  int serve = 0;
  tt::ball::TrajectorySample sample;
};

void writeServes(const std::string& path, const std::vector<PlannedServe>& serves);
/// The stroke-plane crossing read back holds its time and position only (the
/// file has no columns for its velocity and spin, which are zero): re-fly the
/// launch state with the world's physics where they are needed.
std::vector<PlannedServe> readServes(const std::string& path);

/// Samples every serve's true flight, each with its own physics
/// (ballPhysics(physics, serve.seed)), and writes them; returns the row count.
std::size_t writeTruth(const std::string& path, const WorldPhysics& physics,
                       const std::vector<PlannedServe>& serves, double rate_hz, double duration_s);
/// The same with one model for every serve.
std::size_t writeTruth(const std::string& path, const tt::ball::BallModel& model,
                       const std::vector<PlannedServe>& serves, double rate_hz, double duration_s);
std::vector<TruthSample> readTruth(const std::string& path);

}  // namespace tt::world
