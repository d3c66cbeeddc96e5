// PNG plots of one serve of a rally, drawn by gnuplot (pngcairo) from data
// files and a script written beside them: side view (x-z) and top view (x-y)
// of the ball truth, the returned flight and the racket path with the contact,
// and the measured joint trajectories; with motion_node's ball log also the
// observed ball, the predicted stroke points and the prediction error.
#pragma once

#include <optional>
#include <string>
#include <utility>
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
  std::vector<JointSample> joint_reference;      ///< sent references (may be empty)
  /// From motion_node's ball log (all may be empty): observed ball positions
  /// and, per observation, the stroke point predicted after it.
  struct Prediction {
    double t = 0.0;         ///< observation time (world clock)
    double stroke_t = 0.0;  ///< predicted crossing time
    Vec3 stroke = Vec3::Zero();
  };
  std::vector<std::pair<double, Vec3>> observed;
  std::vector<Prediction> predicted;
  /// The true stroke-plane crossing (for the prediction error).
  std::optional<tt::ball::BallState> true_stroke;
  std::optional<Contact> contact;
  Vec3 target = Vec3::Zero();
};

/// Writes <dir>/<stem>_{side,top,joints}.png, and <stem>_prediction.png when
/// there are predictions and the true crossing (and the .dat/.gp inputs);
/// returns the PNG paths. Throws std::runtime_error if gnuplot fails.
std::vector<std::string> writeRallyPlots(const RallyPlotData& data, const std::string& dir,
                                         const std::string& stem);

/// Samples a ball flight every `step_s` until its first event or `duration_s`.
std::vector<tt::ball::BallState> sampleFlight(const tt::ball::BallModel& model,
                                              const tt::ball::BallState& from, double step_s,
                                              double duration_s, bool stop_at_table);

}  // namespace tt::world
