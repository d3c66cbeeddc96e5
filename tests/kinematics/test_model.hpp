// Shared helpers of the kinematics tests: the default arm and random configurations.
#pragma once

#include <random>
#include <string>

#include "tt/kinematics/arm_model.hpp"

namespace tt::kinematics::testing {

inline const ArmModel& defaultArm() {
  static const ArmModel model = ArmModel::loadFile(std::string(TT_CONFIG_DIR) + "/robot.yaml");
  return model;
}

/// Uniform within the joint limits shrunk by `margin` on both sides.
inline JointVector randomConfiguration(const ArmModel& model, std::mt19937& rng,
                                       double margin = 0.0) {
  JointVector q;
  for (int i = 0; i < kJointCount; ++i) {
    std::uniform_real_distribution<double> u(model.limits().lower(i) + margin,
                                             model.limits().upper(i) - margin);
    q(i) = u(rng);
  }
  return q;
}

}  // namespace tt::kinematics::testing
