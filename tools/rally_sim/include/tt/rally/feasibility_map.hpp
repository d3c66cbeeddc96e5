// Where on the stroke region this arm can play: a y-z grid of stroke points
// on the stroke plane, each with the mean incoming ball of the rally's balls,
// planned by the pipeline's own stages (return plan, posture search, joint
// stroke, collision check) from rest at the ready posture. A cell is
// reachable when some racket pose facing the opponent (face normal within
// 70 degrees of -x) puts the face centre there with every joint inside its
// limits and racket and arm clear of table, net and torso (the analytic IK,
// all rolls and both faces); feasible when some pattern (or the one asked
// for) can be played there.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tt/ball/state.hpp"
#include "tt/kinematics/arm_model.hpp"
#include "tt/rally/rally.hpp"
#include "tt/strike/stroke_patterns.hpp"

namespace tt::rally {

struct FeasibilityMapSettings {
  std::optional<strike::StrokePattern> pattern;  ///< one pattern, or any of the five
  double y_min = -0.76, y_max = 0.90;            ///< m, across the table
  double z_min = 0.05, z_max = 0.60;             ///< m, above the table surface
  double step = 0.05;                            ///< m
  ball::Vec3 incoming_velocity{5.0, 0.0, 1.0};   ///< ball velocity at the cells (m/s)
};

struct FeasibilityCell {
  double y = 0.0, z = 0.0;
  bool reachable = false;
  /// Bit p set: pattern p is feasible here.
  unsigned feasible = 0;
};

struct FeasibilityMap {
  double plane_x = 1.25;
  int rows = 0, cols = 0;              ///< rows: z from z_max down; cols: y from y_min up
  std::vector<FeasibilityCell> cells;  ///< rows * cols, row-major
  int reachable = 0;
  int feasible = 0;                  ///< reachable cells where a counted pattern is feasible
  std::array<int, 5> per_pattern{};  ///< reachable cells where pattern p is feasible
  std::optional<strike::StrokePattern> pattern;
  /// Why a pattern was not feasible in a reachable cell, counted over cells x patterns.
  std::map<std::string, int> failures;
};

/// `progress(done, total)` is called after each row.
FeasibilityMap computeFeasibilityMap(const RallySim& sim, const FeasibilityMapSettings& settings,
                                     const std::function<void(int, int)>& progress = {});

/// The text map ('#' feasible, '.' reachable but not feasible, ' ' not
/// reachable), the per-pattern shares and the last line
/// `coverage: F of R reachable cells (X %)`.
std::string formatFeasibilityMap(const FeasibilityMap& map);

/// The heat map as a PNG by gnuplot (pngcairo), its data and script beside
/// it; throws std::runtime_error naming the file when gnuplot fails.
void writeFeasibilityPng(const FeasibilityMap& map, const std::string& png_path);

/// Mean velocity at the stroke plane of the first `count` balls of the sim's source.
ball::Vec3 meanIncomingVelocity(const RallySim& sim, int count);

/// What the planner could play with a perfect prediction: for each ball, its
/// true path through the hitting window, every plane and pattern from each
/// ready posture with the time left after `reaction_s` from the launch.
/// Lines per ball and a tally of the best outcome per ball.
std::string oracleReport(const RallySim& sim, const std::vector<world::PlannedServe>& balls,
                         double reaction_s);

/// Where the arm should wait for a ball: candidate ready postures (per racket
/// position of `racket_positions` and IK branch, the collision-free posture
/// farthest from the joint limits with the face toward the opponent), each
/// ranked by the balls the oracle above finds feasible from rest there alone.
struct ReadySearchSettings {
  std::vector<ball::Vec3> racket_positions;  ///< world (m)
  double reaction_s = 0.25;                  ///< as the oracle's
};

struct ReadyCandidate {
  ball::Vec3 racket = ball::Vec3::Zero();
  kinematics::JointVector joints = kinematics::JointVector::Zero();
  double limit_distance = 0.0;  ///< closest joint-limit distance, share of the range
  int feasible = 0;             ///< balls with a feasible option from rest here
};

/// The candidates, most feasible balls first (ties: farther from the limits).
/// `progress(done, total)` after each candidate.
std::vector<ReadyCandidate> searchReadyPostures(const RallySim& sim,
                                                const std::vector<world::PlannedServe>& balls,
                                                const ReadySearchSettings& settings,
                                                const std::function<void(int, int)>& progress = {});

/// The `shown` best as a table, joints ready to paste into pipeline.yaml.
std::string formatReadySearch(const std::vector<ReadyCandidate>& ranked, int balls, int shown);

}  // namespace tt::rally
