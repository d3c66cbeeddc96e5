// Loading config/ball.yaml: flight, bounce, racket, serve and estimator
// settings (the estimator's are plain numbers here so one file and one
// finish() check cover all ball physics).
#pragma once

#include <string>

#include "tt/ball/racket_model.hpp"
#include "tt/ball/serve.hpp"
#include "tt/ball/trajectory.hpp"

namespace tt::config {
class Reader;
}

namespace tt::ball {

/// Settings of the motion node's ball estimator (motion_node/estimation).
struct EstimatorSettings {
  double measurement_sigma_m = 0.005;   ///< position noise of one observation
  double accel_noise = 2.0;             ///< process noise, m/s^2 / sqrt(Hz)
  double bounce_velocity_sigma = 0.15;  ///< velocity uncertainty added at a bounce, m/s
  /// Uncertainty of the height at which the ball's centre turns at a bounce
  /// (ball and table deform), m: spreads the post-bounce state along the
  /// direction a shifted contact moves it. 0: the contact is exact.
  double bounce_height_sigma_m = 0.0;
  double gate_chi2 = 16.27;            ///< innovation gate (3 dof, 99.9 %)
  int max_consecutive_rejections = 3;  ///< then restart the track
  double init_velocity_sigma = 3.0;    ///< m/s, at track start
  double init_spin_sigma = 100.0;      ///< rad/s, spin prior at track start (mean 0)
  double spin_noise = 5.0;             ///< spin random walk, rad/s / sqrt(s)
  double max_gap_s = 0.1;              ///< restart when observations stop longer
  double stroke_plane_x = 1.25;
  double prediction_horizon_s = 2.0;
  /// Slow online estimation of the table bounce across the balls of a day's
  /// play: after each bounce seen with enough observations on both sides, the
  /// linear law's k (or the impulse law's restitution) moves this fraction of
  /// the way to the bounce measured by the track. 0: off (the configured law).
  double online_bounce_rate = 0.0;
  /// The same for the drag constant: each track's flight before its bounce
  /// measures k_D from the speed it loses (d|v|/dt = -k_D |v|^2 - g v_z/|v|;
  /// the Magnus force is normal to v), and k_D moves this fraction of the way
  /// there, within 30 % of the configured value. 0: off.
  double online_drag_rate = 0.0;
};

struct BallConfig {
  BallModel model{};
  RacketParams racket{};
  ServeRange serve{};
  EstimatorSettings estimator{};
};

/// Reads the `flight:`, `bounce:` and `racket:` sections below `root` into
/// `model` (its flight, bounce and step; the table is left as it is) and
/// `racket`: ball.yaml's physics, and the world's own (world.yaml physics:).
/// Throws tt::config::ConfigError naming file, key and value.
void readBallPhysics(const tt::config::Reader& root, BallModel& model, RacketParams& racket);

/// Reads the sections of `root` (a reader of ball.yaml's root); throws
/// tt::config::ConfigError naming file, key and value.
BallConfig readBallConfig(const tt::config::Reader& root);

/// Loads the file, reads it and rejects unknown keys.
BallConfig loadBallConfig(const std::string& path);

}  // namespace tt::ball
