#include "tt/estimation/ball_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace tt::estimation {

std::string_view toString(UpdateResult r) noexcept {
  switch (r) {
    case UpdateResult::kAccepted:
      return "accepted";
    case UpdateResult::kRejected:
      return "rejected";
    case UpdateResult::kTrackStarting:
      return "track-starting";
    case UpdateResult::kTrackStarted:
      return "track-started";
    case UpdateResult::kTrackRestarted:
      return "track-restarted";
    case UpdateResult::kOutOfOrder:
      return "out-of-order";
  }
  return "unknown";
}

BallEstimator::BallEstimator(const ball::BallModel& model, const ball::EstimatorSettings& settings)
    : model_(model),
      settings_(settings),
      configured_bounce_(model.bounce),
      configured_drag_(model.flight.drag_kd),
      learned_drag_(model.flight.drag_kd) {}

void BallEstimator::reset() noexcept {
  estimate_ = BallEstimate{};
  prediction_ = StrokePrediction{};
  have_first_ = false;
  consecutive_rejections_ = 0;
  observations_after_bounce_ = -1;
  drag_ = DragSegment{};
}

void BallEstimator::startFrom(const Observation& first, const Observation& second) noexcept {
  model_.flight.drag_kd = learned_drag_;  // what earlier tracks learned
  const std::uint64_t restarts = estimate_.restarts;
  estimate_ = BallEstimate{};
  estimate_.restarts = restarts;
  estimate_.ball_id = ++last_ball_id_;
  estimate_.epoch = first.stamp;
  const double dt = toSeconds(second.stamp - first.stamp);
  // Two-point start: velocity from the difference, corrected to the second
  // point for the mean acceleration over the interval.
  ball::Vec3 v = (second.position - first.position) / dt;
  const ball::Vec3 a = ball::flightAcceleration(model_.flight, v, ball::Vec3::Zero());
  v += 0.5 * dt * a;
  estimate_.state.t = dt;
  estimate_.state.position = second.position;
  estimate_.state.velocity = v;
  const double s2 = settings_.measurement_sigma_m * settings_.measurement_sigma_m;
  const double vs = settings_.init_velocity_sigma;
  Mat9& p = estimate_.covariance;
  p.setZero();
  p.block<3, 3>(0, 0) = s2 * Eigen::Matrix3d::Identity();
  p.block<3, 3>(0, 3) = s2 / dt * Eigen::Matrix3d::Identity();
  p.block<3, 3>(3, 0) = s2 / dt * Eigen::Matrix3d::Identity();
  p.block<3, 3>(3, 3) = (2.0 * s2 / (dt * dt) + vs * vs) * Eigen::Matrix3d::Identity();
  const double ws = settings_.init_spin_sigma;
  p.block<3, 3>(6, 6) = ws * ws * Eigen::Matrix3d::Identity();
  estimate_.valid = true;
  estimate_.accepted = 2;
  have_first_ = false;
  consecutive_rejections_ = 0;
  observations_before_bounce_ = 2;
  observations_after_bounce_ = -1;
  drag_ = DragSegment{};
}

void BallEstimator::propagate(double t) noexcept {
  ball::BallState& s = estimate_.state;
  Mat9& p = estimate_.covariance;
  const double q = settings_.accel_noise;
  ball::FlyOptions opt;
  opt.t_end = t;
  opt.check_net = false;  // the filter follows the ball; the net is the predictor's concern
  for (;;) {
    const ball::BallState start = s;
    const ball::FlightEvent ev = ball::flyToNextEvent(model_, s, opt);
    const double dt = s.t - start.t;
    if (ev == ball::FlightEvent::kTableBounce) {
      ball::BallState before = start;
      ball::FlyOptions to_contact;
      to_contact.t_end = s.t;
      to_contact.apply_bounce = false;
      to_contact.check_net = false;
      (void)ball::flyToNextEvent(model_, before, to_contact);
      const Mat9 f =
          flightTransition(model_.flight, 0.5 * (start.velocity + before.velocity), start.spin, dt);
      p = f * p * f.transpose() + processNoise(q, settings_.spin_noise, dt);
      const Mat9 salt = bounceSaltation(model_, before, s);
      // Measure this bounce once the track has seen enough of both sides.
      observations_after_bounce_ = observations_before_bounce_ >= kBounceSideObservations ? 0 : -1;
      observations_before_bounce_ = 0;
      bounce_in_ = before.velocity;
      bounce_spin_in_ = before.spin;
      bounce_t_ = s.t;
      p = salt * p * salt.transpose();
      const double bv = settings_.bounce_velocity_sigma;
      p.block<3, 3>(3, 3) += bv * bv * Eigen::Matrix3d::Identity();
      // Where the deformed ball turns is known to bounce_height_sigma_m only.
      const double bh = settings_.bounce_height_sigma_m;
      if (bh > 0.0) {
        const Vec9 u = bounceHeightSensitivity(salt);
        p += (bh * bh) * (u * u.transpose());
      }
      ++estimate_.bounces;
      if (s.position.x() > 0.0) {
        ++estimate_.robot_bounces;
      }
      continue;
    }
    if (dt > 0.0) {
      const Mat9 f =
          flightTransition(model_.flight, 0.5 * (start.velocity + s.velocity), s.spin, dt);
      p = f * p * f.transpose() + processNoise(q, settings_.spin_noise, dt);
    }
    if (ev != ball::FlightEvent::kTableBounce) {
      // kTimeLimit (reached t), or floor: keep the state where it is.
      return;
    }
  }
}

void BallEstimator::carryBounces(const ball::BallState& old, int old_bounces, int old_robot_bounces,
                                 std::uint64_t old_ball_id) noexcept {
  // The usual cause of a restart within a flight is a bounce that came
  // earlier or harder than the model said: the new track rises from near the
  // table where the old one was. It is the same ball, so it keeps the
  // bounces seen, plus this one if the old track had not bounced yet (it was
  // still falling); else the prediction would wait for a bounce that already
  // happened. Any other restart is a new ball.
  const ball::BallState& now = estimate_.state;
  const double r = model_.table.ball_radius;
  const bool same_ball = (now.position - old.position).norm() < kSameBallDistance;
  const bool low =
      old.position.z() < r + kBounceWindowHeight && now.position.z() < r + kBounceWindowHeight;
  const bool over_table = std::abs(now.position.x()) <= model_.table.halfLength() &&
                          std::abs(now.position.y()) <= model_.table.halfWidth();
  if (!(same_ball && low && over_table && now.velocity.z() > 0.0)) {
    return;
  }
  estimate_.ball_id = old_ball_id;
  const bool counted = old.velocity.z() >= 0.0;  // the model's bounce came first
  estimate_.bounces = old_bounces + (counted ? 0 : 1);
  estimate_.robot_bounces = old_robot_bounces + (!counted && now.position.x() > 0.0 ? 1 : 0);
}

void BallEstimator::adopt(const LearnedBallModel& learned) noexcept {
  if (settings_.online_drag_rate > 0.0 && learned.drags_learned > 0 &&
      std::isfinite(learned.drag_kd)) {
    learned_drag_ = std::clamp(learned.drag_kd, (1.0 - kMaxDragChange) * configured_drag_,
                               (1.0 + kMaxDragChange) * configured_drag_);
    model_.flight.drag_kd = learned_drag_;
    drags_learned_ = learned.drags_learned;
  }
  if (!(settings_.online_bounce_rate > 0.0) || learned.bounces_learned <= 0 ||
      learned.bounce.kind != configured_bounce_.kind) {
    return;
  }
  const auto near = [](double v, double configured) {
    return std::isfinite(v)
               ? std::clamp(v, configured - kMaxBounceChange, configured + kMaxBounceChange)
               : configured;
  };
  ball::TableBounceModel& law = model_.bounce;
  const ball::TableBounceModel& base = configured_bounce_;
  for (int axis = 0; axis < 3; ++axis) {
    law.linear.k[axis] = near(learned.bounce.linear.k[axis], base.linear.k[axis]);
  }
  law.spin.restitution =
      std::min(1.0, near(learned.bounce.spin.restitution, base.spin.restitution));
  law.spin.friction = std::max(0.0, near(learned.bounce.spin.friction, base.spin.friction));
  bounces_learned_ = learned.bounces_learned;
}

void BallEstimator::trackDrag(bool crossed_bounce) noexcept {
  if (crossed_bounce) {
    if (drag_.active) learnDrag();
    drag_ = DragSegment{};  // the flight after it settles again first
    return;
  }
  const ball::BallState& s = estimate_.state;
  const double speed = s.velocity.norm();
  if (!(speed > 1.0)) return;  // too slow to see the drag
  const double vz = s.velocity.z() / speed;
  if (!drag_.active) {
    if (++drag_.observations < kDragSettleObservations) return;
    drag_.active = true;
    drag_.t0 = drag_.last_t = s.t;
    drag_.speed0 = drag_.last_speed = speed;
    drag_.last_vz = vz;
    return;
  }
  const double dt = s.t - drag_.last_t;
  drag_.speed2_integral += 0.5 * dt * (speed * speed + drag_.last_speed * drag_.last_speed);
  drag_.vz_integral += 0.5 * dt * (vz + drag_.last_vz);
  drag_.last_t = s.t;
  drag_.last_speed = speed;
  drag_.last_vz = vz;
}

void BallEstimator::learnDrag() noexcept {
  if (drag_.last_t - drag_.t0 < kDragMinSpan || !(drag_.speed2_integral > 0.0)) return;
  // The speed lost between the two ends: -k_D int |v|^2 dt - g int v_z/|v| dt.
  const double measured =
      -(drag_.last_speed - drag_.speed0 + model_.flight.gravity * drag_.vz_integral) /
      drag_.speed2_integral;
  if (!std::isfinite(measured)) return;
  // Learned for the next tracks: this one keeps the drag it started with (on
  // real flights, one flight's own noisy measurement made its prediction
  // worse: the MPI held-out 200 ms median went from 6.2 to 7.0 mm).
  double& kd = learned_drag_;
  kd = std::clamp(kd + settings_.online_drag_rate * (measured - kd),
                  (1.0 - kMaxDragChange) * configured_drag_,
                  (1.0 + kMaxDragChange) * configured_drag_);
  ++drags_learned_;
}

void BallEstimator::learnBounce() noexcept {
  // The velocity just after the bounce, from the filtered one now: back along
  // the flight by the mean acceleration (the last few tens of ms).
  const ball::BallState& s = estimate_.state;
  const double dt = s.t - bounce_t_;
  const ball::Vec3 out =
      s.velocity - dt * ball::flightAcceleration(model_.flight, s.velocity, s.spin);
  const ball::Vec3& in = bounce_in_;
  if (!(in.z() < -0.5) || !(out.z() > 0.1)) {
    return;  // too flat to measure
  }
  const double rate = settings_.online_bounce_rate;
  ball::TableBounceModel& law = model_.bounce;
  const ball::TableBounceModel& base = configured_bounce_;
  const auto toward = [&](double current, double measured, double configured) {
    const double next = current + rate * (measured - current);
    return std::clamp(next, configured - kMaxBounceChange, configured + kMaxBounceChange);
  };
  if (law.kind == ball::BounceKind::kLinear) {
    // Restitution from v_z, the tangential factors where that speed is large.
    const ball::Vec3& b = law.linear.b;
    law.linear.k.z() = toward(law.linear.k.z(), (out.z() - b.z()) / in.z(), base.linear.k.z());
    for (int axis = 0; axis < 2; ++axis) {
      if (std::abs(in[axis]) > 1.0) {
        law.linear.k[axis] =
            toward(law.linear.k[axis], (out[axis] - b[axis]) / in[axis], base.linear.k[axis]);
      }
    }
  } else {
    law.spin.restitution =
        std::min(1.0, toward(law.spin.restitution, (out.z() - law.spin.normal_offset) / -in.z(),
                             base.spin.restitution));
    // Friction from a bounce that clearly slid (its tangential change well
    // below the rolling limit 2/5 of the contact's slip): |dv_t| = mu jn.
    const double r = model_.table.ball_radius;
    ball::Vec3 slip = in + bounce_spin_in_.cross(ball::Vec3(0.0, 0.0, -r));
    slip.z() = 0.0;
    ball::Vec3 dv = out - in;
    const double jn = dv.z();
    dv.z() = 0.0;
    if (jn > 0.5 && dv.norm() < 0.3 * slip.norm()) {
      law.spin.friction =
          std::max(0.0, toward(law.spin.friction, dv.norm() / jn, base.spin.friction));
    }
  }
  ++bounces_learned_;
}

void BallEstimator::remember(const Observation& obs) noexcept {
  for (int i = kRecent - 1; i > 0; --i) {
    rejected_[static_cast<std::size_t>(i)] = rejected_[static_cast<std::size_t>(i - 1)];
  }
  rejected_[0] = obs;
}

void BallEstimator::repredict() noexcept {
  PredictionRequest req;
  req.plane_x = settings_.stroke_plane_x;
  req.horizon_s = settings_.prediction_horizon_s;
  req.robot_bounces_seen = estimate_.robot_bounces;
  prediction_ = predictStroke(model_, estimate_.state, estimate_.covariance, req);
}

StrokePrediction BallEstimator::predictToPlane(double plane_x) const noexcept {
  if (!estimate_.valid) {
    return {};
  }
  PredictionRequest req;
  req.plane_x = plane_x;
  req.horizon_s = settings_.prediction_horizon_s;
  req.robot_bounces_seen = estimate_.robot_bounces;
  return predictStroke(model_, estimate_.state, estimate_.covariance, req);
}

PredictedPath BallEstimator::predictPath(const PathRequest& request) const noexcept {
  if (!estimate_.valid) {
    return {};
  }
  PathRequest req = request;
  req.robot_bounces_seen = estimate_.robot_bounces;
  return estimation::predictPath(model_, estimate_.state, estimate_.covariance, req);
}

UpdateResult BallEstimator::update(const Observation& obs) noexcept {
  if (!obs.position.allFinite()) {
    ++estimate_.rejected;
    return UpdateResult::kRejected;
  }
  if (!estimate_.valid) {
    const double gap = toSeconds(obs.stamp - first_.stamp);
    if (!have_first_ || gap > settings_.max_gap_s || gap <= 0.0) {
      if (have_first_ && gap <= 0.0) {
        return UpdateResult::kOutOfOrder;
      }
      first_ = obs;
      have_first_ = true;
      return UpdateResult::kTrackStarting;
    }
    startFrom(first_, obs);
    repredict();
    return UpdateResult::kTrackStarted;
  }

  const double t = toSeconds(obs.stamp - estimate_.epoch);
  if (t <= estimate_.state.t) {
    return UpdateResult::kOutOfOrder;
  }
  if (t - estimate_.state.t > settings_.max_gap_s) {
    // Lost the ball for too long: the old track says nothing about this one.
    ++estimate_.restarts;
    estimate_.valid = false;
    first_ = obs;
    have_first_ = true;
    return UpdateResult::kTrackStarting;
  }

  // Predict to the observation, then gate and update (H = [I 0]).
  const ball::BallState saved_state = estimate_.state;
  const Mat9 saved_cov = estimate_.covariance;
  const int saved_bounces = estimate_.bounces;
  const int saved_robot_bounces = estimate_.robot_bounces;
  const std::uint64_t saved_ball_id = estimate_.ball_id;
  const int saved_before_bounce = observations_before_bounce_;
  const int saved_after_bounce = observations_after_bounce_;
  const ball::Vec3 saved_bounce_in = bounce_in_;
  const ball::Vec3 saved_bounce_spin_in = bounce_spin_in_;
  const double saved_bounce_t = bounce_t_;
  propagate(t);
  const double r2 = settings_.measurement_sigma_m * settings_.measurement_sigma_m;
  const Mat9& p = estimate_.covariance;
  const Eigen::Matrix3d s = p.topLeftCorner<3, 3>() + r2 * Eigen::Matrix3d::Identity();
  const ball::Vec3 innovation = obs.position - estimate_.state.position;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(s);
  const double d2 = innovation.dot(ldlt.solve(innovation));
  if (!(d2 <= settings_.gate_chi2)) {
    // Keep the estimate as it was: a false detection must not move it.
    estimate_.state = saved_state;
    estimate_.covariance = saved_cov;
    estimate_.bounces = saved_bounces;
    estimate_.robot_bounces = saved_robot_bounces;
    observations_before_bounce_ = saved_before_bounce;
    observations_after_bounce_ = saved_after_bounce;
    bounce_in_ = saved_bounce_in;
    bounce_spin_in_ = saved_bounce_spin_in;
    bounce_t_ = saved_bounce_t;
    ++estimate_.rejected;
    remember(obs);
    if (++consecutive_rejections_ >= settings_.max_consecutive_rejections) {
      // The model lost the ball (or a new ball): restart from the two latest
      // rejected observations, which agree with each other.
      ++estimate_.restarts;
      const Observation latest = rejected_[0];
      const Observation previous = rejected_[1];
      startFrom(previous, latest);
      carryBounces(saved_state, saved_bounces, saved_robot_bounces, saved_ball_id);
      repredict();
      return UpdateResult::kTrackRestarted;
    }
    return UpdateResult::kRejected;
  }
  consecutive_rejections_ = 0;
  // K = P H^T S^-1 (9x3)
  const Eigen::Matrix<double, kStateSize, 3> ph = p.leftCols<3>();
  const Eigen::Matrix<double, 3, kStateSize> kt = ldlt.solve(ph.transpose());
  const Vec9 dx = kt.transpose() * innovation;
  estimate_.state.position += dx.head<3>();
  estimate_.state.velocity += dx.segment<3>(3);
  estimate_.state.spin += dx.tail<3>();
  // Joseph form keeps P symmetric positive definite.
  Mat9 ikh = Mat9::Identity();
  ikh.leftCols<3>() -= kt.transpose();
  const Eigen::Matrix<double, kStateSize, 3> k = kt.transpose();
  estimate_.covariance = ikh * p * ikh.transpose() + r2 * k * k.transpose();
  ++estimate_.accepted;
  if (settings_.online_drag_rate > 0.0) trackDrag(bounce_t_ != saved_bounce_t);
  if (settings_.online_bounce_rate > 0.0) {
    if (observations_after_bounce_ >= 0) {
      if (++observations_after_bounce_ == kBounceSideObservations) {
        learnBounce();
        observations_after_bounce_ = -1;
      }
    } else {
      ++observations_before_bounce_;
    }
  }
  repredict();
  return UpdateResult::kAccepted;
}

}  // namespace tt::estimation
