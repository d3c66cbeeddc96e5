// The ball-to-stroke pipeline (paper section 4): every observation goes
// through the estimator; while the predicted strike is farther away than the
// commit time, each new stroke-point prediction is re-planned (return plan ->
// stroke trajectory + IK) and handed to the servo through the mailbox. Then
// the arm is committed, strikes, follows through and returns to ready.
//
// States: idle -> tracking (a ball coming to the robot) -> striking
// (committed) -> recovering (follow-through and return) -> idle; fault on a
// servo stop until clearFault(). A ball it cannot play leaves the arm at (or
// sends it back to) the ready posture, and the reason is counted.
// Transitions are logged by poll() (queued where they happen, transition_log.hpp);
// onObservation() never logs. onObservation() and poll() run on the run-loop
// thread, never on the servo thread.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "tt/ball/config.hpp"
#include "tt/core/time.hpp"
#include "tt/estimation/ball_estimator.hpp"
#include "tt/kinematics/arm_model.hpp"
#include "tt/kinematics/joint_stroke.hpp"
#include "tt/kinematics/stroke.hpp"
#include "tt/pipeline/pipeline_config.hpp"
#include "tt/pipeline/strike_candidates.hpp"
#include "tt/pipeline/stroke_search.hpp"
#include "tt/pipeline/trajectory_mailbox.hpp"
#include "tt/pipeline/transition_log.hpp"
#include "tt/servo/cycle_stats.hpp"
#include "tt/strike/return_planner.hpp"
#include "tt/strike/strategy.hpp"

namespace tt::pipeline {

enum class State { idle, tracking, striking, recovering, fault };
enum class SkipReason {
  none,
  no_stroke_point,  ///< no playable hitting point on the predicted path
  not_reachable,    ///< hitting points or racket states beyond the arm's reach
  plan_failed,      ///< no return plan (net, target) for any option
  ik_unreachable,   ///< the racket pose has no joint solution inside the limits
  limits,           ///< reachable, but every stroke exceeds a speed/acceleration limit
  collision,        ///< the stroke would touch the table, the net or the torso
};

[[nodiscard]] std::string_view toString(State s) noexcept;
[[nodiscard]] std::string_view toString(SkipReason r) noexcept;

struct PipelineCounters {
  std::uint64_t observations = 0;
  std::uint64_t tracked = 0;    ///< balls that came toward the robot
  std::uint64_t reachable = 0;  ///< of which at least one plan succeeded
  std::uint64_t struck = 0;     ///< strikes executed (committed plan reached T)
  std::uint64_t no_stroke_point = 0;
  std::uint64_t not_reachable = 0;
  std::uint64_t plan_failed = 0;
  std::uint64_t ik_unreachable = 0;
  std::uint64_t limits = 0;
  std::uint64_t collision = 0;
  std::uint64_t plans = 0;        ///< plans handed to the servo (re-plans included)
  std::uint64_t repositions = 0;  ///< moves to the other ready posture (side picked early)
  std::uint64_t faults = 0;
  /// Strikes per pattern (index = strike::StrokePattern).
  std::array<std::uint64_t, 5> pattern_strikes{};
};

/// Latency per stage (ns), rings of the latest samples.
struct PipelineLatency {
  explicit PipelineLatency(std::size_t n = 4096)
      : estimate(n), plan(n), publish_to_bus(n), observation_to_bus(n) {}
  servo::SampleRing estimate;            ///< observation in -> estimate updated
  servo::SampleRing plan;                ///< estimate -> plan published
  servo::SampleRing publish_to_bus;      ///< published -> first servo cycle using it
  servo::SampleRing observation_to_bus;  ///< observation in -> new reference on the bus
};

struct PipelineModels {
  ball::BallConfig ball;
  strike::StrokeSettings strokes;
  kinematics::StrokeSettings
      stroke_kinematics;  ///< the Cartesian planner (not used by the pipeline)
  kinematics::JointStrokeSettings joint_stroke;  ///< the stroke planner the pipeline uses
  /// The stroke strategy (config.choice == strategy); empty with a fixed choice.
  std::optional<strike::StrategyPolicy> strategy;
};

/// ball.yaml, strokes.yaml and the strategy of `config` from `config_dir`;
/// throws tt::config::ConfigError naming the file.
PipelineModels loadPipelineModels(const std::string& config_dir, const PipelineConfig& config);

class Pipeline {
 public:
  /// `model` and `mailbox`, `source` and `clock` must outlive the pipeline.
  Pipeline(const PipelineConfig& config, const PipelineModels& models,
           const kinematics::ArmModel& model, TrajectoryMailbox& mailbox,
           const PlanReferenceSource& source, const Clock& clock);

  /// One observation (capture time in the motion clock). Never allocates or throws.
  void onObservation(const estimation::Observation& obs) noexcept;
  /// Time-driven transitions and the bus-latency metric; logs the transitions
  /// queued since the last poll.
  void poll(Nanos now) noexcept;
  /// The servo stopped (drive fault, lost link, ...): no more plans.
  void onServoFault() noexcept;
  /// Back to idle after a fault (the servo was restarted).
  void clearFault() noexcept;

  [[nodiscard]] State state() const noexcept { return state_; }
  /// Idle with no motion under way: the arm waits at rest in its ready posture
  /// (after the start-up move to the first configured one, once poll() made it).
  [[nodiscard]] bool waitingAtReady() const noexcept {
    return state_ == State::idle && !repositioning_ &&
           (at_first_ready_ || config_.ready_count == 0);
  }
  [[nodiscard]] SkipReason lastSkip() const noexcept { return last_skip_; }
  [[nodiscard]] const PipelineCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const PipelineLatency& latency() const noexcept { return latency_; }
  [[nodiscard]] const strike::StrikePlan& lastStrike() const noexcept { return strike_; }
  /// Motion clock time of the current plan's strike (0 if none).
  [[nodiscard]] Nanos plannedStrikeTime() const noexcept { return plan_strike_; }
  [[nodiscard]] const estimation::BallEstimator& estimator() const noexcept { return estimator_; }
  /// The estimator continues from what another one learned (BallEstimator::adopt).
  void adoptLearned(const estimation::LearnedBallModel& learned) noexcept {
    estimator_.adopt(learned);
  }
  /// The latest stroke planning result and its diagnostics (why limits failed a plan).
  [[nodiscard]] kinematics::Result lastStrokeResult() const noexcept { return stroke_result_; }
  [[nodiscard]] const kinematics::JointStrokeDiagnostics& lastStrokeDiagnostics() const noexcept {
    return workspace_.diagnostics;
  }
  /// The search's latest evaluation (the played option, or why the last one failed).
  [[nodiscard]] const StrokeSearch& search() const noexcept { return search_; }
  /// The hitting candidates of the latest observation (diagnostics).
  [[nodiscard]] const StrikeCandidates& debugCandidates() const noexcept { return candidates_; }
  /// The pattern of the current plan.
  [[nodiscard]] strike::StrokePattern plannedPattern() const noexcept { return planned_pattern_; }
  /// The landing point (x, y) on the opponent's half the current plan aims at
  /// (the strategy's choice; StrikePlan holds only the predicted landing).
  [[nodiscard]] const Eigen::Vector2d& plannedTarget() const noexcept { return planned_target_; }

 private:
  void transition(State next) noexcept;
  void logTransitions() noexcept;
  void plan(const estimation::Observation& obs, Nanos entered, Nanos estimated) noexcept;
  void skip(SkipReason reason) noexcept;
  void endTrack() noexcept;
  void holdReady(Nanos now) noexcept;
  void repositionFor(const estimation::PredictedPath& path, Nanos now) noexcept;
  void publishMove(const kinematics::JointVector& to, Nanos now) noexcept;

  PipelineConfig config_;
  const kinematics::ArmModel& model_;
  kinematics::JointStrokeSettings stroke_settings_;
  estimation::BallEstimator estimator_;
  strike::ReturnPlanner planner_;
  std::optional<strike::StrategyPolicy> strategy_;
  StrokeSearch search_;
  StrikeCandidates candidates_;
  kinematics::KinematicsData collision_fk_;
  kinematics::JointStrokeWorkspace workspace_;
  TrajectoryMailbox& mailbox_;
  const PlanReferenceSource& source_;
  const Clock& clock_;

  State state_ = State::idle;
  TransitionLog transitions_;
  SkipReason last_skip_ = SkipReason::none;
  PipelineCounters counters_;
  PipelineLatency latency_;
  strike::StrikePlan strike_{};
  kinematics::Result stroke_result_ = kinematics::Result::Ok;
  std::uint64_t track_ball_ = 0;  // the estimator's ball id of the current track
  bool track_counted_ = false;
  bool track_reachable_ = false;
  bool have_plan_ = false;                // a stroke plan (not "hold ready") is with the servo
  kinematics::JointVector rest_posture_;  // where the arm rests between plans
  kinematics::JointVector planned_end_posture_;  // where the current plan ends
  const PlannedStroke* executing_ = nullptr;     // the plan last published (read-only here)
  Nanos plan_start_ = 0;
  Nanos plan_strike_ = 0;
  Nanos plan_end_ = 0;
  strike::StrokePattern planned_pattern_ = strike::StrokePattern::kPushBlock;
  Eigen::Vector2d planned_target_ = Eigen::Vector2d::Zero();
  std::uint64_t balls_ = 0;      // tracks started: the strategy's ball counter
  bool repositioning_ = false;   // the plan with the servo moves to another ready posture
  bool repositioned_ = false;    // this ball already chose its ready posture
  bool at_first_ready_ = false;  // the move to the first ready posture was made
  std::array<kinematics::Vector3, 2> ready_racket_{};  // racket centre of each ready posture
  Nanos last_observation_ = 0;
  std::uint64_t next_id_ = 1;
  std::uint64_t pending_id_ = 0;  // published, not yet seen on the bus
  Nanos pending_published_ = 0;
  Nanos pending_entered_ = 0;
};

}  // namespace tt::pipeline
