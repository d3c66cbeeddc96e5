#include "tt/pipeline/pipeline.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "tt/geometry/euler_zyz.hpp"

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
    case SkipReason::limits:
      return "joint limits";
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
      mailbox_(mailbox),
      source_(source),
      clock_(clock) {
  ready_rotation_ = kinematics::readyRacketPose(model).linear();
  (void)geometry::zyzFromRotation(ready_rotation_, ready_euler_);
}

void Pipeline::transition(State next) noexcept {
  if (next == state_) return;
  // Transitions are rare (a few per serve): logging them costs nothing on the
  // servo thread, which never runs this code.
  spdlog::info("pipeline: {} -> {}{}{}", toString(state_), toString(next),
               next == State::idle && last_skip_ != SkipReason::none ? ", ball not played: " : "",
               next == State::idle && last_skip_ != SkipReason::none ? toString(last_skip_) : "");
  state_ = next;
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
      case SkipReason::limits:
        ++counters_.limits;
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
  if (!have_plan_) return;
  // A plan the arm already follows is finished instead: it stays within the
  // limits and ends at ready, where switching to ready mid-swing would jump.
  if (state_ != State::fault && plan_start_ <= now + fromSeconds(config_.replan_delay_s)) return;
  PlannedStroke& slot = mailbox_.back();
  slot.trajectory.reset(0.0, 0.003);
  slot.id = 0;  // the reference source plays the ready posture
  slot.start = now;
  slot.strike = 0;
  slot.published_at = now;
  mailbox_.publish();
  have_plan_ = false;
  plan_strike_ = 0;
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
  if (e.epoch != track_epoch_) {  // a new track: the previous ball is over
    if (state_ == State::tracking) endTrack();
    track_epoch_ = e.epoch;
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
  if (p.status != PredictionStatus::kOk) {
    skip(SkipReason::no_stroke_point);
    if (p.status == PredictionStatus::kPassed) endTrack();
    holdReady(estimated);
    return;
  }
  const Nanos strike_at = estimator_.estimate().stampOf(p.at_plane.t);
  const Nanos to_strike = strike_at - estimated;
  if (to_strike < fromSeconds(config_.commit_time_s)) return;  // poll() commits or ends
  if (std::max(p.sigma_y, p.sigma_z) > config_.max_prediction_sigma_m) {
    skip(SkipReason::no_stroke_point);
    return;
  }
  const Eigen::Vector3d shoulder = model_.shoulderInWorld().translation();
  if ((p.at_plane.position - shoulder).norm() > config_.reach_fraction * model_.reach()) {
    skip(SkipReason::not_reachable);
    holdReady(estimated);
    return;
  }
  strike::PlanRequest request;
  request.incoming = p.at_plane;
  request.target = config_.target;
  request.pattern = config_.pattern;
  const strike::StrikePlan s = planner_.plan(request);
  if (s.status != strike::PlanStatus::kOk) {
    skip(SkipReason::plan_failed);
    holdReady(estimated);
    return;
  }
  if ((s.racket_position - shoulder).norm() > config_.reach_fraction * model_.reach()) {
    skip(SkipReason::not_reachable);
    holdReady(estimated);
    return;
  }
  kinematics::StrokeRequest sr;
  sr.position = s.racket_position;
  // Either rubber, any turn about the normal: the face nearest the ready one.
  const kinematics::Matrix3 face =
      kinematics::nearestFaceRotation(s.racket_rotation, ready_rotation_, true);
  (void)geometry::zyzFromRotationNear(face, ready_euler_, sr.euler_zyz);
  sr.linear_velocity = s.racket_velocity;
  sr.angular_velocity = s.racket_angular_velocity;
  sr.backswing_time = config_.backswing_time_s;
  // Before the arm moves, the motion starts approach_time before the strike
  // from rest at ready. Once it moves (or will have by the time a new plan
  // reaches the servo), a re-plan starts from the executed plan's state at
  // that time, so the reference stays continuous. Starts sit on the servo grid
  // counted back from the strike, so one sample falls exactly on it.
  const Nanos dt = fromSeconds(stroke_settings_.clik.period);
  const Nanos earliest = estimated + fromSeconds(config_.replan_delay_s);
  // (A plan that has ended holds ready at rest: a new ball starts from rest.)
  const bool moving =
      have_plan_ && executing_ != nullptr && plan_start_ <= earliest && earliest < plan_end_;
  Nanos start =
      moving ? earliest : std::max(earliest, strike_at - fromSeconds(config_.approach_time_s));
  start = strike_at - ((strike_at - start) / dt) * dt;
  const double stroke_time = toSeconds(strike_at - start);
  if (stroke_time < config_.min_stroke_time_s) {
    skip(SkipReason::limits);
    return;
  }
  sr.stroke_time = stroke_time;
  if (moving) {
    kinematics::JointVector q, qd;
    executing_->trajectory.reference(toSeconds(start - executing_->start), q, qd);
    sr.from_start_state = true;
    sr.start_position = q;
    sr.start_velocity = qd;
  }
  PlannedStroke& slot = mailbox_.back();
  const kinematics::Result r =
      kinematics::planJointStroke(model_, stroke_settings_, workspace_, sr, slot.trajectory);
  stroke_result_ = r;
  if (r != kinematics::Result::Ok) {
    // While the arm moves the executed plan stays: it is within the limits and
    // returns to ready, where a jump back to "hold ready" would not.
    if (moving) return;
    skip(r == kinematics::Result::TargetNotReachedInTime ? SkipReason::limits
                                                         : SkipReason::plan_failed);
    holdReady(estimated);
    return;
  }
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
  strike_ = s;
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
        transition(State::recovering);
      }
      break;
    case State::recovering:
      if (now >= plan_end_) {
        have_plan_ = false;  // the plan ended at ready; nothing to cancel
        estimator_.reset();
        endTrack();
      }
      break;
    case State::idle:
    case State::fault:
      break;
  }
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
