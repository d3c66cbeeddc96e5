#include "tt/kinematics/stroke.hpp"

#include <algorithm>
#include <cmath>

#include "tt/geometry/euler_zyz.hpp"
#include "tt/geometry/pose.hpp"
#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/kinematics/quintic.hpp"

namespace tt::kinematics {
namespace {

// A racket trajectory: position and ZYZ Euler quintics over one phase.
struct RacketPath {
  Quintic<Vector3> position;
  Quintic<Vector3> euler;

  // The pose and twist (v, omega = T(euler) euler_dot) at time t.
  void sample(double t, ClikTarget& target) const noexcept {
    Vector3 a, e, ed, edd;
    Vector3 v;
    position.evaluate(t, target.position, v, a);
    euler.evaluate(t, e, ed, edd);
    target.rotation = geometry::rotationFromZyz(e);
    if (t < 0.0 || t > position.duration()) {
      ed.setZero();  // held before the start and after the end
      v.setZero();
    }
    target.velocity.head<3>() = v;
    target.velocity.tail<3>() = geometry::angularVelocityFromZyzRates(e, ed);
  }
};

// Tracks `path` with the CLIK at t_k = first + k * period (k = 0..count-1, in
// the path's clock), appending (q_k, qd_k). qd_k is the CLIK command at t_k;
// positions advance with the second-order Adams-Bashforth rule
// q_k+1 = q_k + dt (3/2 qd_k - 1/2 qd_k-1): as accurate as a predictor-
// corrector here for one CLIK evaluation per period, so the pose error stays
// far below what the feedback would otherwise have to remove.
Result trackPath(const ArmModel& model, const StrokeSettings& settings, StrokeWorkspace& ws,
                 const RacketPath& path, const RacketPath* continuation, double first, int count,
                 JointVector& q, JointVector& qd_prev, JointTrajectory& out, bool record) noexcept {
  const double dt = settings.clik.period;
  const JointLimits& lim = model.limits();
  // The target after the end of this phase follows the next phase.
  const auto path_or_next = [&](double t, ClikTarget& target) {
    if (continuation != nullptr && t > path.position.duration()) {
      continuation->sample(t - path.position.duration(), target);
    } else {
      path.sample(t, target);
    }
  };
  ClikTarget target;
  path.sample(first, target);
  for (int k = 0; k < count; ++k) {
    const double t = first + k * dt;
    JointVector qd;
    const Result step = clikStep(model, settings.clik, ws.clik, target, q, qd_prev, qd);
    if (record) {
      if (step == Result::Limited) {
        ++ws.diagnostics.limited_steps;
      } else if (step == Result::Damped) {
        ++ws.diagnostics.damped_steps;
      }
      ws.diagnostics.min_manipulability =
          std::min(ws.diagnostics.min_manipulability, ws.clik.manipulability);
    }
    if (!out.push(q, qd)) {
      return Result::CapacityExceeded;
    }
    // Second-order Adams-Bashforth: one CLIK evaluation per period. A joint
    // speeding up toward a limit inside its braking zone moves by qd * dt
    // instead, the displacement the CLIK's braking bound assumes (with the
    // extra AB2 term braking could become infeasible).
    JointVector advance = dt * (1.5 * qd - 0.5 * qd_prev);
    for (int i = 0; i < kJointCount; ++i) {
      const double v = qd(i);
      const double room = v > 0.0 ? lim.upper(i) - q(i) : q(i) - lim.lower(i);
      const double braking = v * v / (2.0 * lim.max_acceleration(i)) + 2.0 * std::abs(v) * dt;
      if (std::abs(advance(i)) > std::abs(v) * dt && room < braking) {
        advance(i) = v * dt;
      }
    }
    q = (q + advance).cwiseMax(lim.lower).cwiseMin(lim.upper);
    path_or_next(t + dt, target);
    qd_prev = qd;
  }
  return Result::Ok;
}

bool finite(const StrokeRequest& r) {
  return std::isfinite(r.stroke_time) && r.position.allFinite() && r.euler_zyz.allFinite() &&
         r.linear_velocity.allFinite() && r.angular_velocity.allFinite();
}

struct Approach {
  RacketPath path;
  RacketPath follow;  // the follow-through after T
  Vector3 stroke_euler_rates;
  int steps = 0;  // N: samples 0..N, the last at T
};

Result buildApproach(const ArmModel& model, const StrokeSettings& settings,
                     const StrokeRequest& request, Approach& approach) noexcept {
  if (!finite(request) || request.stroke_time < settings.min_stroke_time ||
      request.stroke_time > settings.max_stroke_time) {
    return Result::InvalidRequest;
  }
  const Transform ready = readyRacketPose(model);
  Vector3 ready_euler;
  // The ready orientation's Euler triple nearest the target's, so the Euler
  // path takes the short way and never wraps by 2 pi.
  geometry::zyzFromRotationNear(ready.linear(), request.euler_zyz, ready_euler);
  if (geometry::zyzRatesFromAngularVelocity(request.euler_zyz, request.angular_velocity,
                                            approach.stroke_euler_rates) !=
      geometry::EulerStatus::Ok) {
    return Result::InvalidRequest;  // beta = 0 or pi: Euler rates undefined for this omega
  }
  const double t = request.stroke_time;
  const Vector3 zero = Vector3::Zero();
  approach.path.position = Quintic<Vector3>(ready.translation(), zero, zero, request.position,
                                            request.linear_velocity, zero, t);
  approach.path.euler = Quintic<Vector3>(ready_euler, zero, zero, request.euler_zyz,
                                         approach.stroke_euler_rates, zero, t);
  approach.steps = static_cast<int>(std::ceil(t / settings.clik.period - 1e-9));
  // Follow-through: from the stroke state to rest at p_s + v_s t_f / 2 (and
  // the same for the Euler angles), a quintic with zero end velocity.
  const double tf = settings.follow_through_time;
  approach.follow.position =
      Quintic<Vector3>(request.position, request.linear_velocity, zero,
                       request.position + 0.5 * tf * request.linear_velocity, zero, zero, tf);
  approach.follow.euler =
      Quintic<Vector3>(request.euler_zyz, approach.stroke_euler_rates, zero,
                       request.euler_zyz + 0.5 * tf * approach.stroke_euler_rates, zero, zero, tf);
  return Result::Ok;
}

void measureStrokeState(const ArmModel& model, StrokeWorkspace& ws, const StrokeRequest& request,
                        const JointVector& q, const JointVector& qd) noexcept {
  StrokeDiagnostics& d = ws.diagnostics;
  forwardKinematics(model, q, ws.clik.fk);
  racketJacobianWorld(ws.clik.fk, ws.clik.jacobian);
  const Twist twist = ws.clik.jacobian * qd;
  d.position = ws.clik.fk.racket.translation();
  geometry::zyzFromRotationNear(ws.clik.fk.racket.linear(), request.euler_zyz, d.euler_zyz);
  d.linear_velocity = twist.head<3>();
  d.angular_velocity = twist.tail<3>();
  d.position_error = (d.position - request.position).norm();
  d.orientation_error = geometry::orientationError(geometry::rotationFromZyz(request.euler_zyz),
                                                   ws.clik.fk.racket.linear())
                            .norm();
  d.euler_error = (d.euler_zyz - request.euler_zyz).cwiseAbs().maxCoeff();
  d.velocity_error = (d.linear_velocity - request.linear_velocity).norm();
  d.angular_velocity_error = (d.angular_velocity - request.angular_velocity).norm();
}

}  // namespace

Transform readyRacketPose(const ArmModel& model) noexcept {
  return racketPose(model, model.ready());
}

Result planApproach(const ArmModel& model, const StrokeSettings& settings, StrokeWorkspace& ws,
                    const StrokeRequest& request, JointTrajectory& out) noexcept {
  Approach approach;
  if (const Result r = buildApproach(model, settings, request, approach); r != Result::Ok) {
    return r;
  }
  const double dt = settings.clik.period;
  const double first = request.stroke_time - approach.steps * dt;
  out.reset(first, dt);
  ws.diagnostics = StrokeDiagnostics{};
  ws.diagnostics.min_manipulability = 1e300;
  JointVector q = model.ready();
  JointVector qd_prev = JointVector::Zero();
  // Samples 0..N, the last one at t = T.
  if (const Result r = trackPath(model, settings, ws, approach.path, &approach.follow, first,
                                 approach.steps + 1, q, qd_prev, out, true);
      r != Result::Ok) {
    return r;
  }
  ws.next_position = q;
  out.strike_index = out.size() - 1;
  out.follow_through_end = out.size() - 1;
  measureStrokeState(model, ws, request, out.position(out.strike_index),
                     out.velocity(out.strike_index));
  const StrokeDiagnostics& d = ws.diagnostics;
  if (d.position_error > settings.position_tolerance ||
      d.orientation_error > settings.orientation_tolerance ||
      d.velocity_error > settings.velocity_tolerance ||
      d.angular_velocity_error > settings.angular_velocity_tolerance) {
    return Result::TargetNotReachedInTime;
  }
  return Result::Ok;
}

Result planStroke(const ArmModel& model, const StrokeSettings& settings, StrokeWorkspace& ws,
                  const StrokeRequest& request, JointTrajectory& out) noexcept {
  const Result approach_result = planApproach(model, settings, ws, request, out);
  if (approach_result != Result::Ok && approach_result != Result::TargetNotReachedInTime) {
    return approach_result;
  }
  const double dt = settings.clik.period;
  const JointLimits& lim = model.limits();

  // Follow-through: from the stroke state (as planned) to rest, continuing
  // from the state trackPath advanced to after the stroke sample.
  JointVector q = ws.next_position;
  JointVector qd_prev = out.velocity(out.strike_index);
  {
    Approach approach;
    buildApproach(model, settings, request, approach);  // valid: planApproach accepted it
    const int steps = static_cast<int>(std::ceil(settings.follow_through_time / dt - 1e-9));
    if (const Result r = trackPath(model, settings, ws, approach.follow, nullptr, dt, steps, q,
                                   qd_prev, out, false);
        r != Result::Ok) {
      return r;
    }
    out.follow_through_end = out.size() - 1;
  }

  // Return to ready: a joint quintic from the last state (velocity qd_prev,
  // zero acceleration) to the ready posture at rest. Start from the
  // rest-to-rest estimate (peaks 1.875 D/T in speed, 5.7735 D/T^2 in
  // acceleration) and lengthen until sampled peaks keep a 5% margin on every
  // velocity and acceleration limit.
  const JointVector zero = JointVector::Zero();
  double duration = settings.min_return_time;
  for (int i = 0; i < kJointCount; ++i) {
    const double dist = std::abs(model.ready()(i) - q(i));
    duration = std::max(duration, 1.875 * dist / lim.max_velocity(i));
    duration = std::max(duration, std::sqrt(5.7735 * dist / lim.max_acceleration(i)));
  }
  duration *= settings.return_time_margin;
  // The start speed is already within the limits; it may itself use more than 95%.
  const double start_ratio = (qd_prev.cwiseAbs().array() / lim.max_velocity.array()).maxCoeff();
  const double allowed = std::max(0.95, start_ratio);
  for (int attempt = 0; attempt < 40; ++attempt) {
    const Quintic<JointVector> trial(q, qd_prev, zero, model.ready(), zero, zero, duration);
    double worst = 0.0;
    JointVector p, v, a;
    for (int s = 0; s <= 64; ++s) {
      trial.evaluate(duration * s / 64.0, p, v, a);
      worst = std::max(worst, (v.cwiseAbs().array() / lim.max_velocity.array()).maxCoeff());
      worst = std::max(worst, (a.cwiseAbs().array() / lim.max_acceleration.array()).maxCoeff());
    }
    if (worst <= allowed) {
      break;
    }
    duration *= 1.1;
  }
  const int steps = static_cast<int>(std::ceil(duration / dt));
  duration = steps * dt;
  const Quintic<JointVector> back(q, qd_prev, zero, model.ready(), zero, zero, duration);
  JointVector p, v, a;
  for (int k = 0; k <= steps; ++k) {
    back.evaluate(k * dt, p, v, a);
    p = p.cwiseMax(lim.lower).cwiseMin(lim.upper);
    if (!out.push(p, v)) {
      return Result::CapacityExceeded;
    }
  }
  return approach_result;
}

}  // namespace tt::kinematics
