#include "tt/replay/serve_track.hpp"

#include "tt/ball/config.hpp"
#include "tt/ball/serve.hpp"
#include "tt/ball/trajectory.hpp"

namespace tt::replay {

std::vector<link::TrackSample> generateServeTrack(const ServeTrackOptions& options) {
  const auto config = ball::loadBallConfig(options.ball_config_path);
  const auto initial = ball::generateServe(config.model, config.serve, options.seed);
  const auto trajectory =
      ball::sampleTrajectory(config.model, initial, options.rate_hz, options.duration_s);
  std::vector<link::TrackSample> track;
  track.reserve(trajectory.samples.size());
  for (const auto& s : trajectory.samples) {
    link::TrackSample sample;
    sample.observation.sequence = track.size() + 1;
    sample.observation.capture_time = fromSeconds(s.state.t - initial.t);
    sample.observation.position_m = {s.state.position.x(), s.state.position.y(),
                                     s.state.position.z()};
    sample.producer = "tt_replay";
    track.push_back(sample);
  }
  return track;
}

}  // namespace tt::replay
