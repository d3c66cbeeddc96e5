// Settings of the ball-to-stroke pipeline, loaded from config/pipeline.yaml.
#pragma once

#include <Eigen/Core>
#include <string>

#include "tt/strike/stroke_patterns.hpp"

namespace tt::pipeline {

struct PipelineConfig {
  /// No re-planning closer than this to the predicted strike (s): the arm is
  /// committed to the last plan from then on.
  double commit_time_s = 0.12;
  /// The stroke motion starts this long before the strike (s); before that the
  /// arm waits at the ready posture, so early re-plans are free.
  double approach_time_s = 0.45;
  /// The swing from rest at the backswing pose lasts this long (s); the
  /// approach before it brings the racket there (0: no backswing).
  double backswing_time_s = 0.0;
  /// A re-plan while the arm moves starts from the executed plan's state this
  /// long after the estimate (s): after the planning time and the servo's lead.
  double replan_delay_s = 0.02;
  /// Plans with less time than this before the strike are refused (s).
  double min_stroke_time_s = 0.1;
  /// Landing point (x, y) on the opponent's half (x < 0).
  Eigen::Vector2d target{-0.8, 0.0};
  strike::StrokePattern pattern = strike::StrokePattern::kDrive;
  /// Stroke points farther than this fraction of the arm's reach from the
  /// shoulder are not attempted (quick reachability check before IK).
  double reach_fraction = 0.95;
  /// Largest sigma of the predicted stroke point (m) the pipeline plans on.
  double max_prediction_sigma_m = 0.05;
  /// Trajectory buffer (samples of the servo period) per plan.
  int trajectory_capacity = 1024;
};

/// Loads the file; throws tt::config::ConfigError naming file, key and value.
PipelineConfig loadPipelineConfig(const std::string& path);

}  // namespace tt::pipeline
