// PNG plots of one serve of a rally, drawn by gnuplot (pngcairo) from data
// files and a script written beside them: side view (x-z) and top view (x-y)
// of the ball truth, the returned flight and the racket path with the contact,
// and the measured joint trajectories.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tt/ball/state.hpp"
#include "tt/world/contact.hpp"
#include "tt/world/racket_track.hpp"

namespace tt::world {

struct RallyPlotData {
  int serve = 0;
  std::vector<tt::ball::BallState> ball_truth;   ///< incoming flight
  std::vector<tt::ball::BallState> ball_return;  ///< after the contact (empty if none)
  std::vector<RacketSample> racket;              ///< racket poses (FK of the feedback)
  std::vector<JointSample> joints;               ///< measured joint positions
  std::optional<Contact> contact;
  Vec3 target = Vec3::Zero();
};

/// Writes <dir>/<stem>_{side,top,joints}.png (and the .dat/.gp inputs);
/// returns the PNG paths. Throws std::runtime_error if gnuplot fails.
std::vector<std::string> writeRallyPlots(const RallyPlotData& data, const std::string& dir,
                                         const std::string& stem);

/// Samples a ball flight every `step_s` until its first event or `duration_s`.
std::vector<tt::ball::BallState> sampleFlight(const tt::ball::BallModel& model,
                                              const tt::ball::BallState& from, double step_s,
                                              double duration_s, bool stop_at_table);

}  // namespace tt::world
