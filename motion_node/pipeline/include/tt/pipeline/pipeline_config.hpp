// Settings of the ball-to-stroke pipeline, loaded from config/pipeline.yaml.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "tt/kinematics/joint_stroke.hpp"
#include "tt/kinematics/stroke_posture.hpp"
#include "tt/kinematics/types.hpp"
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

  /// Where the ball may be struck: anywhere on the predicted path between two
  /// planes x = const after its bounce (window), or on the stroke plane only
  /// (fixed_plane: the paper's x = 1.25 m, the estimator's plane).
  enum class Hitting { window, fixed_plane };
  Hitting hitting = Hitting::window;
  double hitting_x_first = 1.05;  ///< m, first candidate plane of the window
  double hitting_x_last = 1.50;   ///< m, last
  int hitting_planes = 6;         ///< candidate planes in the window
  /// Lowest ball centre above the table surface worth striking at (m).
  double min_ball_height_m = 0.05;
  /// How the pattern and target are chosen: by the strategy policy
  /// (strategy.yaml) per ball, or always `pattern` and `target` above (fixed).
  enum class Choice { strategy, fixed };
  Choice choice = Choice::strategy;
  std::string strategy_path;  ///< resolved against the config's folder
  /// Candidate evaluations (return plan + posture) per observation: bounds
  /// the search on the run-loop thread; it goes on at the next observation.
  int evaluations_per_observation = 3;
  /// Racket and arm keep at least this from table, net and torso (m).
  double collision_margin_m = 0.02;
  /// Ready postures the arm waits in (at start-up it moves there from
  /// robot.yaml's ready): the plan returns to the one nearest the stroke posture.
  std::array<kinematics::JointVector, 2> ready_postures{};
  /// With two ready postures: the side is picked (and the arm moved to the
  /// ready posture nearest the predicted hitting point) once a prediction of
  /// the hitting region is this sharp (1-sigma, m); 0: never before the
  /// stroke (a stroke then returns to the ready posture nearest to it).
  double side_choice_sigma_m = 0.0;
  int ready_count = 0;  ///< postures in ready_postures; 0: robot.yaml's ready only
  kinematics::PostureSettings posture;
  /// The joint stroke planner's settings (`stroke:`; absent: its defaults).
  kinematics::JointStrokeSettings joint_stroke;
};

/// Loads the file; throws tt::config::ConfigError naming file, key and value.
PipelineConfig loadPipelineConfig(const std::string& path);

}  // namespace tt::pipeline
