// Prediction of the stroke point: where and when the ball crosses the stroke
// plane x = const after its bounce on the robot's half (paper section 4.4),
// with its uncertainty and a status for every way it can fail.
#pragma once

#include <string_view>

#include "tt/ball/trajectory.hpp"
#include "tt/estimation/linearization.hpp"

namespace tt::estimation {

enum class PredictionStatus {
  kOk,            ///< bounces once on the robot's half, then crosses the plane
  kNoTrack,       ///< no state estimate yet
  kNeverReaches,  ///< flies away from the robot, or too slowly for the horizon
  kNet,           ///< hits the net
  kOut,           ///< misses the robot's half (long, wide, or to the floor)
  kDoubleBounce,  ///< bounces twice on the robot's half before the plane
  kPassed,        ///< already beyond the plane
};

[[nodiscard]] std::string_view toString(PredictionStatus s) noexcept;

struct StrokePrediction {
  PredictionStatus status = PredictionStatus::kNoTrack;
  ball::BallState at_plane{};  ///< state at the crossing (t in estimator seconds)
  ball::BallState bounce{};    ///< state just after the robot-side bounce
  /// 1-sigma uncertainty of the crossing: y, z (m) and time (s).
  double sigma_y = 0.0;
  double sigma_z = 0.0;
  double sigma_t = 0.0;
};

struct PredictionRequest {
  double plane_x = 1.25;
  double horizon_s = 2.0;
  /// Bounces on the robot's half already seen by the track (0 or 1).
  int robot_bounces_seen = 0;
};

/// Predicts from `state` with covariance `cov` (9x9: position, velocity, spin).
/// Allocation-free; about one RK4 step per model.step_s of flight.
[[nodiscard]] StrokePrediction predictStroke(const ball::BallModel& model,
                                             const ball::BallState& state, const Mat9& cov,
                                             const PredictionRequest& request) noexcept;

}  // namespace tt::estimation
