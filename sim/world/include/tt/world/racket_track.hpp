// The racket path the arm really took: logged drive feedback (measured joint
// positions) turned into racket poses with motion_node/kinematics' forward
// kinematics.
//
// Joint log format (CSV, header line, one row per servo cycle):
//   t_s,q1,q2,q3,q4,q5,q6,q7
// t_s on the world clock in seconds (the clock of world_sim's truth files),
// q in radians, joint order of config/robot.yaml.
#pragma once

#include <string>
#include <vector>

#include "tt/kinematics/arm_model.hpp"
#include "tt/kinematics/types.hpp"
#include "tt/world/contact.hpp"

namespace tt::world {

struct JointSample {
  double t = 0.0;
  tt::kinematics::JointVector q = tt::kinematics::JointVector::Zero();
};

/// Reads a joint log; throws TruthFileError (truth_file.hpp) naming file and
/// line on bad rows, non-finite values or times that go backwards.
std::vector<JointSample> readJointLog(const std::string& path);
void writeJointLog(const std::string& path, const std::vector<JointSample>& samples);

/// Racket poses by forward kinematics, one per joint sample.
std::vector<RacketSample> racketTrack(const tt::kinematics::ArmModel& arm,
                                      const std::vector<JointSample>& joints);

/// The samples with t in [t_begin, t_end).
std::vector<JointSample> jointWindow(const std::vector<JointSample>& joints, double t_begin,
                                     double t_end);

/// Reachable for the summary: the point within the arm's reach of the
/// shoulder, less `margin`.
bool withinReach(const tt::kinematics::ArmModel& arm, const Vec3& point, double margin) noexcept;

}  // namespace tt::world
