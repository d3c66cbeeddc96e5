// Result codes of the kinematics algorithms (Ruckig style: the real-time path
// reports, it never throws).
#pragma once

#include <string_view>

namespace tt::kinematics {

enum class Result {
  Ok,                      ///< done exactly as asked
  Limited,                 ///< a joint position/velocity/acceleration bound cut the task velocity
  Damped,                  ///< near a singularity: damped least squares, task met approximately
  NotConverged,            ///< position IK ran out of iterations
  Unreachable,             ///< the pose is outside the workspace or joint limits
  TargetNotReachedInTime,  ///< stroke: limits kept the racket from the stroke state at time T
  InvalidRequest,          ///< non-finite or out-of-range input
  CapacityExceeded,        ///< the trajectory buffer is too small for the plan
};

constexpr std::string_view toString(Result r) {
  switch (r) {
    case Result::Ok:
      return "ok";
    case Result::Limited:
      return "limited";
    case Result::Damped:
      return "damped";
    case Result::NotConverged:
      return "not converged";
    case Result::Unreachable:
      return "unreachable";
    case Result::TargetNotReachedInTime:
      return "target not reached in time";
    case Result::InvalidRequest:
      return "invalid request";
    case Result::CapacityExceeded:
      return "capacity exceeded";
  }
  return "unknown";
}

}  // namespace tt::kinematics
