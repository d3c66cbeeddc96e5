#include "tt/pipeline/pipeline.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "tt/geometry/euler_zyz.hpp"
#include "tt/kinematics/quintic.hpp"
#include "tt/pipeline/stroke_builder.hpp"
#include "tt/pipeline/stroke_collision.hpp"

namespace tt::pipeline {

std::string_view toString(State s) noexcept {
  switch (s) {
    case State::idle:
      return "idle";
    case State::tracking:
      return "tracking";
    case State::striking:
      return "striking";
    case State::recovering:
      return "recovering";
    case State::fault:
      return "fault";
  }
  return "?";
}

std::string_view toString(SkipReason r) noexcept {
  switch (r) {
    case SkipReason::none:
      return "none";
    case SkipReason::no_stroke_point:
      return "no stroke point";
    case SkipReason::not_reachable:
      return "not reachable";
    case SkipReason::plan_failed:
      return "plan failed";
    case SkipReason::ik_unreachable:
      return "no IK inside the joint limits";
    case SkipReason::limits:
      return "joint limits";
    case SkipReason::collision:
      return "collision";
  }
  return "?";
}

Pipeline::Pipeline(const PipelineConfig& config, const PipelineModels& models,
                   const kinematics::ArmModel& model, TrajectoryMailbox& mailbox,
                   const PlanReferenceSource& source, const Clock& clock)
    : config_(config),
      model_(model),
      stroke_settings_(models.joint_stroke),
      estimator_(models.ball.model, models.ball.estimator),
      planner_(models.ball.model, models.ball.racket, models.strokes),
      strategy_(models.strategy),
      search_(config_, model, planner_, strategy_ ? &*strategy_ : nullptr),
      mailbox_(mailbox),
      source_(source),
      clock_(clock) {
  config_.posture.follow_through_time = stroke_settings_.follow_through_time;
  config_.posture.collision_margin = config_.collision_margin_m;
  for (int k = 0; k < config_.ready_count; ++k) {
    if (!model.withinLimits(config_.ready_postures[static_cast<std::size_t>(k)])) {
      throw std::invalid_argument("pipeline: ready_postures[" + std::to_string(k) +
                                  "] lies outside robot.yaml's joint limits");
    }
  }
  if (config_.choice == PipelineConfig::Choice::strategy && !strategy_) {
    throw std::invalid_argument("pipeline: choice 'strategy' needs a loaded strategy policy");
  }
  // The servo starts holding robot.yaml's ready posture; poll() moves the arm
  // to the first configured ready posture when that is another one.
  rest_posture_ = model.ready();
  for (int k = 0; k < config_.ready_count; ++k) {
    ready_racket_[static_cast<std::size_t>(k)] =
        kinematics::racketPose(model, config_.ready_postures[static_cast<std::size_t>(k)])
            .translation();
  }
}

PipelineModels loadPipelineModels(const std::string& config_dir, const PipelineConfig& config) {
  PipelineModels m;
  m.ball = ball::loadBallConfig(config_dir + "/ball.yaml");
  m.strokes = strike::loadStrokeSettings(config_dir + "/strokes.yaml");
  m.joint_stroke = config.joint_stroke;
  if (config.choice == PipelineConfig::Choice::strategy) {
    m.strategy = strike::loadStrategy(config.strategy_path);
  }
  return m;
}

void Pipeline::transition(State next) noexcept {
  if (next == state_) return;
  // A ball that was played is not "not played" for an earlier re-plan's refusal.
  const bool unplayed = next == State::idle && !track_reachable_ && last_skip_ != SkipReason::none;
  // Queued, not logged: formatting and the sink stay off the observation path.
  transitions_.push({state_, next, unplayed, last_skip_});
  state_ = next;
}

void Pipeline::logTransitions() noexcept {
  const std::uint64_t dropped = transitions_.drain([](const TransitionEvent& e) {
    spdlog::info("pipeline: {} -> {}{}{}", toString(e.from), toString(e.to),
                 e.unplayed ? ", ball not played: " : "", e.unplayed ? toString(e.reason) : "");
  });
  if (dropped > 0) spdlog::warn("pipeline: {} transitions not logged (queue full)", dropped);
}

void Pipeline::skip(SkipReason reason) noexcept {
  last_skip_ = reason;
}

void Pipeline::endTrack() noexcept {
  if (track_counted_ && !track_reachable_) {
    switch (last_skip_) {
      case SkipReason::not_reachable:
        ++counters_.not_reachable;
        break;
      case SkipReason::plan_failed:
        ++counters_.plan_failed;
        break;
      case SkipReason::ik_unreachable:
        ++counters_.ik_unreachable;
        break;
      case SkipReason::limits:
        ++counters_.limits;
        break;
      case SkipReason::collision:
        ++counters_.collision;
        break;
      case SkipReason::no_stroke_point:
      case SkipReason::none:
        ++counters_.no_stroke_point;
        break;
    }
  }
  transition(State::idle);
  track_counted_ = false;
  track_reachable_ = false;
  last_skip_ = SkipReason::none;
}

void Pipeline::holdReady(Nanos now) noexcept {
  if (!have_plan_ || repositioning_) return;
  // A plan the arm already follows is finished instead: it stays within the
  // limits and ends at ready, where switching to ready mid-swing would jump.
  if (state_ != State::fault && plan_start_ <= now + fromSeconds(config_.replan_delay_s)) return;
  PlannedStroke& slot = mailbox_.back();
  slot.trajectory.reset(0.0, 0.003);
  // The plan had not started: the arm is still where it rests, and stays.
  (void)slot.trajectory.push(rest_posture_, kinematics::JointVector::Zero());
  slot.id = 0;  // the reference source holds the posture of its one sample
  slot.start = now;
  slot.strike = 0;
  slot.published_at = now;
  mailbox_.publish();
  have_plan_ = false;
  plan_strike_ = 0;
}

void Pipeline::repositionFor(const estimation::PredictedPath& path, Nanos now) noexcept {
  if (repositioned_ || config_.ready_count < 2 || repositioning_ ||
      config_.side_choice_sigma_m <= 0.0) {
    return;
  }
  // The side is picked from the first prediction of the hitting region, while
  // it is still too uncertain to plan a stroke on: the sooner the arm waits on
  // the right side, the more time the stroke has.
  const estimation::PathPoint* point = nullptr;
  for (int k = 0; k < path.count; ++k) {
    const estimation::PathPoint& p = path.points[static_cast<std::size_t>(k)];
    if (p.after_robot_bounce && std::max(p.sigma_y, p.sigma_z) < config_.side_choice_sigma_m) {
      point = &p;
      break;
    }
  }
  if (point == nullptr) return;
  repositioned_ = true;
  int nearest = 0;
  for (int k = 1; k < config_.ready_count; ++k) {
    if ((ready_racket_[static_cast<std::size_t>(k)] - point->state.position).norm() <
        (ready_racket_[static_cast<std::size_t>(nearest)] - point->state.position).norm()) {
      nearest = k;
    }
  }
  publishMove(config_.ready_postures[static_cast<std::size_t>(nearest)], now);
}

void Pipeline::publishMove(const kinematics::JointVector& to, Nanos now) noexcept {
  if ((to - rest_posture_).cwiseAbs().maxCoeff() < 1e-6) return;
  // Rest to rest within the limits (the quintic's peaks 1.875 D/T and 5.7735 D/T^2).
  const kinematics::JointLimits& lim = model_.limits();
  double duration = 0.1;
  for (int i = 0; i < kinematics::kJointCount; ++i) {
    const double d = std::abs(to(i) - rest_posture_(i));
    duration = std::max({duration, 1.875 * d / (0.95 * lim.max_velocity(i)),
                         std::sqrt(5.7735 * d / (0.95 * lim.max_acceleration(i)))});
  }
  const double dt = stroke_settings_.clik.period;
  const kinematics::JointVector zero = kinematics::JointVector::Zero();
  const kinematics::Quintic<kinematics::JointVector> move(rest_posture_, zero, zero, to, zero, zero,
                                                          duration);
  PlannedStroke& slot = mailbox_.back();
  slot.trajectory.reset(0.0, dt);
  kinematics::JointVector q, qd, qdd;
  const int samples = static_cast<int>(std::ceil(duration / dt)) + 1;
  for (int k = 0; k < samples; ++k) {
    move.evaluate(k * dt, q, qd, qdd);
    if (!slot.trajectory.push(q, qd)) return;  // never: capacity >> a reposition
  }
  const Nanos start = now + fromSeconds(config_.replan_delay_s);
  slot.start = start;
  slot.strike = 0;
  slot.id = next_id_++;
  slot.published_at = now;
  executing_ = &slot;
  mailbox_.publish();
  ++counters_.repositions;
  have_plan_ = true;
  repositioning_ = true;
  plan_start_ = start;
  plan_strike_ = std::numeric_limits<Nanos>::max() / 2;  // never commits
  plan_end_ = start + fromSeconds(slot.trajectory.endTime());
  planned_end_posture_ = to;
}

void Pipeline::onObservation(const estimation::Observation& obs) noexcept {
  const Nanos entered = clock_.now();
  ++counters_.observations;
  last_observation_ = obs.stamp;
  if (state_ == State::fault || state_ == State::striking || state_ == State::recovering) return;
  (void)estimator_.update(obs);
  const Nanos estimated = clock_.now();
  latency_.estimate.add(estimated - entered);
  const estimation::BallEstimate& e = estimator_.estimate();
  if (!e.valid) return;
  // A new ball (not a track restarted on the same ball): the previous one is over.
  if (e.ball_id != track_ball_) {
    if (state_ == State::tracking) endTrack();
    track_ball_ = e.ball_id;
    search_.newBall(balls_++);
    repositioned_ = false;
  }
  plan(obs, entered, estimated);
}

void Pipeline::plan(const estimation::Observation& obs, Nanos entered, Nanos estimated) noexcept {
  const estimation::StrokePrediction& p = estimator_.prediction();
  using estimation::PredictionStatus;
  if (p.status == PredictionStatus::kNoTrack || p.status == PredictionStatus::kNeverReaches) return;
  if (!track_counted_) {
    if (p.status == PredictionStatus::kPassed) return;
    track_counted_ = true;
    ++counters_.tracked;
    transition(State::tracking);
  }
  if (have_plan_ && estimated >= plan_strike_ - fromSeconds(config_.commit_time_s)) {
    return;  // committed: poll() strikes
  }
  // Stage 1: hitting points on the predicted path.
  const estimation::BallEstimate& e = estimator_.estimate();
  const estimation::PredictedPath path = estimator_.predictPath(
      pathRequest(config_, estimator_.settings().stroke_plane_x,
                  estimator_.settings().prediction_horizon_s, e.robot_bounces));
  if (path.status == PredictionStatus::kPassed && !have_plan_) {
    // Seen past the hitting window (real cameras keep watching): the reason
    // stays the search's, if it ran, not "no stroke point".
    if (search_.ballFailure() == OptionFailure::none) skip(SkipReason::no_stroke_point);
    endTrack();
    return;
  }
  // The plan starts on the servo grid counted back from the strike; before the
  // arm moves it waits at rest, once it moves a re-plan continues the executed
  // plan's state at the earliest time a new plan can reach the servo.
  const Nanos earliest = estimated + fromSeconds(config_.replan_delay_s);
  const double earliest_t = toSeconds(earliest - e.epoch);
  collectCandidates(config_, model_, path, earliest_t,
                    std::max(config_.min_stroke_time_s, config_.commit_time_s), candidates_);
  if (!have_plan_ || repositioning_) repositionFor(path, estimated);
  if (candidates_.count == 0) {
    // Keep the most telling reason of this ball: once it was searched, the
    // hitting points run out only because the ball passes by.
    if (search_.ballFailure() == OptionFailure::none) {
      skip(candidates_.out_of_reach > 0 ? SkipReason::not_reachable : SkipReason::no_stroke_point);
    }
    holdReady(estimated);
    return;
  }
  const bool moving =
      have_plan_ && executing_ != nullptr && plan_start_ <= earliest && earliest < plan_end_;
  kinematics::JointVector q0 = rest_posture_;
  kinematics::JointVector qd0 = kinematics::JointVector::Zero();
  if (moving) executing_->trajectory.reference(toSeconds(earliest - executing_->start), q0, qd0);
  // Stages 2-4: strategy, return plan, posture (bounded per observation).
  // From rest the motion starts at most approach_time_s before the strike.
  const StrokeEvaluation* option =
      search_.step(candidates_, q0, earliest_t,
                   moving ? std::numeric_limits<double>::infinity() : config_.approach_time_s);
  if (option == nullptr) {
    switch (search_.ballFailure()) {
      case OptionFailure::return_plan:
      case OptionFailure::none:
        skip(SkipReason::plan_failed);
        break;
      case OptionFailure::reach:
        skip(SkipReason::not_reachable);
        break;
      case OptionFailure::ik:
        skip(SkipReason::ik_unreachable);
        break;
      case OptionFailure::collision:
        skip(SkipReason::collision);
        break;
      case OptionFailure::limits:
        skip(SkipReason::limits);
        break;
    }
    if (!moving) holdReady(estimated);
    return;
  }
  const Nanos strike_at = e.stampOf(option->candidate.ball.t);
  const Nanos dt = fromSeconds(stroke_settings_.clik.period);
  Nanos start =
      moving ? earliest : std::max(earliest, strike_at - fromSeconds(config_.approach_time_s));
  start = strike_at - ((strike_at - start) / dt) * dt;
  const double stroke_time = toSeconds(strike_at - start);
  if (stroke_time < config_.min_stroke_time_s) {
    skip(SkipReason::limits);
    return;
  }
  // Stage 5: the joint stroke.
  const kinematics::StrokeRequest sr =
      buildStrokeRequest(config_, model_, *option, stroke_time, q0, qd0, moving);
  PlannedStroke& slot = mailbox_.back();
  const kinematics::Result r =
      kinematics::planJointStroke(model_, stroke_settings_, workspace_, sr, slot.trajectory);
  stroke_result_ = r;
  if (r != kinematics::Result::Ok) {
    search_.dropKept();
    // While the arm moves the executed plan stays: it is within the limits and
    // returns to rest, where a jump back to "hold" would not.
    if (moving) return;
    skip(r == kinematics::Result::TargetNotReachedInTime ? SkipReason::limits
                                                         : SkipReason::plan_failed);
    holdReady(estimated);
    return;
  }
  // Stage 6: clear of the table, the net and the torso on every sample.
  const StrokeCollision collision =
      checkStrokeCollision(model_, slot.trajectory, config_.collision_margin_m, collision_fk_);
  if (collision.collides) {
    search_.dropKept();
    if (moving) return;
    skip(SkipReason::collision);
    holdReady(estimated);
    return;
  }
  // Stage 7: publish.
  const Nanos published = clock_.now();
  slot.start = start;
  slot.strike = strike_at;
  slot.id = next_id_++;
  slot.published_at = published;
  slot.observed_at = obs.stamp;
  executing_ = &slot;  // never the back slot again until the next publish
  mailbox_.publish();
  latency_.plan.add(published - estimated);
  ++counters_.plans;
  pending_id_ = slot.id;
  pending_published_ = published;
  pending_entered_ = entered;
  have_plan_ = true;
  plan_start_ = start;
  plan_strike_ = strike_at;
  plan_end_ = start + fromSeconds(slot.trajectory.endTime());
  planned_end_posture_ = sr.end_posture;
  repositioning_ = false;
  planned_pattern_ = option->option.pattern;
  planned_target_ = option->option.target;
  strike_ = option->strike;
  if (!track_reachable_) {
    track_reachable_ = true;
    ++counters_.reachable;
  }
  last_skip_ = SkipReason::none;
}

void Pipeline::poll(Nanos now) noexcept {
  if (pending_id_ != 0 && source_.takenId() == pending_id_) {
    const Nanos on_bus = source_.takenAt();
    latency_.publish_to_bus.add(on_bus - pending_published_);
    latency_.observation_to_bus.add(on_bus - pending_entered_);
    pending_id_ = 0;
  }
  if (state_ == State::idle && !have_plan_ && !at_first_ready_ && config_.ready_count > 0) {
    at_first_ready_ = true;
    publishMove(config_.ready_postures[0], now);
  }
  if (repositioning_ && now >= plan_end_) {
    // At the other ready posture, at rest: the arm waits there now.
    repositioning_ = false;
    have_plan_ = false;
    rest_posture_ = planned_end_posture_;
  }
  switch (state_) {
    case State::tracking:
      if (have_plan_ && now >= plan_strike_ - fromSeconds(config_.commit_time_s)) {
        transition(State::striking);
      } else if (now - last_observation_ > fromSeconds(estimator_.settings().max_gap_s) * 2) {
        holdReady(now);
        endTrack();
      }
      break;
    case State::striking:
      if (now >= plan_strike_) {
        ++counters_.struck;
        ++counters_.pattern_strikes[static_cast<std::size_t>(planned_pattern_)];
        transition(State::recovering);
      }
      break;
    case State::recovering:
      if (now >= plan_end_) {
        have_plan_ = false;  // the plan ended at rest; nothing to cancel
        rest_posture_ = planned_end_posture_;
        estimator_.reset();
        endTrack();
      }
      break;
    case State::idle:
    case State::fault:
      break;
  }
  logTransitions();
}

void Pipeline::onServoFault() noexcept {
  if (state_ == State::fault) return;
  ++counters_.faults;
  transition(State::fault);
  holdReady(clock_.now());
}

void Pipeline::clearFault() noexcept {
  if (state_ != State::fault) return;
  estimator_.reset();
  track_counted_ = false;
  track_reachable_ = false;
  last_skip_ = SkipReason::none;
  transition(State::idle);
}

}  // namespace tt::pipeline
