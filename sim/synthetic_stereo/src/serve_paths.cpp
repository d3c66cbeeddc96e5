#include "tt/synthetic_stereo/serve_paths.hpp"

namespace tt::synthetic_stereo {

std::vector<ScheduledPath> makeServePaths(const ball::BallModel& model,
                                          const ball::ServeRange& range,
                                          const ServeSchedule& schedule, double& duration_s) {
  std::vector<ScheduledPath> paths;
  double t = schedule.lead_in_s;
  for (int i = 0; i < schedule.serves; ++i) {
    const ball::BallState initial =
        ball::generateServe(model, range, schedule.seed + static_cast<std::uint64_t>(i));
    const ball::SampledTrajectory trajectory =
        ball::sampleTrajectory(model, initial, 2000.0, schedule.max_flight_s);
    std::vector<PathSample> samples;
    samples.reserve(trajectory.samples.size());
    for (const ball::TrajectorySample& s : trajectory.samples) {
      // Past the robot's end, or fallen well below the table top: over.
      if (s.state.position.x() > schedule.end_x || s.state.position.z() < -0.3) {
        break;
      }
      samples.push_back({s.state.t, s.state.position});
    }
    if (samples.size() < 2) {
      continue;
    }
    BallPath path(std::move(samples));
    const double length = path.endTime() - path.startTime();
    paths.push_back(ScheduledPath{t, std::move(path)});
    t += length + schedule.gap_s;
  }
  duration_s = t;
  return paths;
}

}  // namespace tt::synthetic_stereo
