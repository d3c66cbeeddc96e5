// Return planning (paper section 4.4): from the incoming ball at the stroke
// point, a target landing point on the opponent's half and a stroke pattern,
//  1. solve the outgoing ball velocity that lands on the target after the
//     pattern's flight time (shooting with Newton on the flight model, spin
//     included), raising the arc while the net margin is not met;
//  2. solve the racket normal and normal speed that turn the incoming ball
//     into that outgoing ball through the racket rebound model, with the
//     pattern's brush speed along the face (friction, spin);
//  3. iterate 1-2 until the outgoing spin agrees;
//  4. express the racket state: position, ZYZ Euler, linear and angular velocity.
// Allocation-free and exception-free; failures come back as a Status.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "tt/ball/racket_model.hpp"
#include "tt/ball/trajectory.hpp"
#include "tt/strike/stroke_patterns.hpp"

namespace tt::strike {

enum class PlanStatus {
  kOk,
  kTargetOffTable,  ///< target not inside the opponent's half
  kNetUnclearable,  ///< even the longest allowed flight does not clear the net
  kNoConvergence,   ///< a solver did not converge (degenerate incoming ball)
  kInvalidInput,    ///< non-finite input or a ball not moving toward the robot
};

[[nodiscard]] std::string_view toString(PlanStatus s) noexcept;

/// The racket at the stroke: what the kinematics planner consumes. The racket
/// frame R has its z axis along the face normal (pointing toward the
/// opponent, away from the racket) and its x axis along the face's upward
/// direction; R = [x y z] in world.
struct StrikePlan {
  PlanStatus status = PlanStatus::kNoConvergence;
  double stroke_time = 0.0;                                   ///< t of the incoming ball state
  Eigen::Vector3d racket_position = Eigen::Vector3d::Zero();  ///< face centre, world (m)
  Eigen::Matrix3d racket_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d racket_euler_zyz = Eigen::Vector3d::Zero();         ///< (alpha, beta, gamma)
  Eigen::Vector3d racket_velocity = Eigen::Vector3d::Zero();          ///< world (m/s)
  Eigen::Vector3d racket_angular_velocity = Eigen::Vector3d::Zero();  ///< world (rad/s)
  Eigen::Vector3d contact_normal = Eigen::Vector3d::UnitZ();          ///< = R z axis
  Eigen::Vector3d outgoing_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d outgoing_spin = Eigen::Vector3d::Zero();
  Eigen::Vector3d landing_point = Eigen::Vector3d::Zero();  ///< predicted first contact
  double landing_time = 0.0;
  double flight_time_s = 0.0;
  double net_clearance_m = 0.0;  ///< lowest height of the ball bottom above the net top
};

struct PlanRequest {
  ball::BallState incoming;           ///< ball at the stroke point (after its bounce)
  Eigen::Vector2d target{-0.8, 0.0};  ///< landing point (x, y) on the opponent's half
  StrokePattern pattern = StrokePattern::kDrive;
};

class ReturnPlanner {
 public:
  ReturnPlanner(const ball::BallModel& model, const ball::RacketParams& racket,
                const StrokeSettings& settings);

  [[nodiscard]] StrikePlan plan(const PlanRequest& request) const noexcept;

  [[nodiscard]] const ball::BallModel& model() const noexcept { return model_; }
  [[nodiscard]] const ball::RacketParams& racket() const noexcept { return racket_; }
  [[nodiscard]] const StrokeSettings& settings() const noexcept { return settings_; }

 private:
  ball::BallModel model_;
  ball::RacketParams racket_;
  StrokeSettings settings_;
};

/// Simulates the outgoing ball after the planned racket state meets `incoming`
/// (racket rebound then flight) to its first event: for checking plans.
ball::FlightEvent simulateReturn(const ball::BallModel& model, const ball::RacketParams& racket,
                                 const ball::BallState& incoming, const StrikePlan& plan,
                                 ball::BallState& first_event, double& min_net_clearance) noexcept;

}  // namespace tt::strike
