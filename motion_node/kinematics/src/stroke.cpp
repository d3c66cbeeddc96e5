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

// The whole racket path on the plan clock: one or two approach segments
// (start -> [backswing ->] stroke) and the follow-through after T.
struct StrokePath {
  static constexpr int kMaxSegments = 3;
  RacketPath segment[kMaxSegments];
  double begin[kMaxSegments] = {0.0, 0.0, 0.0};
  int count = 0;

  void add(const RacketPath& path, double at) noexcept {
    segment[count] = path;
    begin[count] = at;
    ++count;
  }
  // The segment active at t (the first before its start, the last after its
  // end: held at rest there).
  void sample(double t, ClikTarget& target) const noexcept {
    int i = 0;
    while (i + 1 < count && t >= begin[i + 1]) ++i;
    segment[i].sample(t - begin[i], target);
  }
};

// Tracks `path` with the CLIK at t_k = first + k * period (k = 0..count-1, on
// the plan clock), appending (q_k, qd_k). qd_k is the CLIK command at t_k;
// positions advance with the second-order Adams-Bashforth rule
// q_k+1 = q_k + dt (3/2 qd_k - 1/2 qd_k-1): as accurate as a predictor-
// corrector here for one CLIK evaluation per period, so the pose error stays
// far below what the feedback would otherwise have to remove.
Result trackPath(const ArmModel& model, const StrokeSettings& settings, StrokeWorkspace& ws,
                 const StrokePath& path, double first, int count, JointVector& q,
                 JointVector& qd_prev, JointTrajectory& out, bool record) noexcept {
  const double dt = settings.clik.period;
  const JointLimits& lim = model.limits();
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
    path.sample(t + dt, target);
    qd_prev = qd;
  }
  return Result::Ok;
}

bool finite(const StrokeRequest& r) {
  return std::isfinite(r.stroke_time) && r.position.allFinite() && r.euler_zyz.allFinite() &&
         r.linear_velocity.allFinite() && r.angular_velocity.allFinite() &&
         std::isfinite(r.backswing_time) &&
         (!r.from_start_state || (r.start_position.allFinite() && r.start_velocity.allFinite()));
}

struct Approach {
  StrokePath path;  // approach segments, then the follow-through from T
  Vector3 stroke_euler_rates;
  int steps = 0;  // N: samples 0..N, the last at T
};

Result buildApproach(const ArmModel& model, const StrokeSettings& settings,
                     const StrokeRequest& request, ClikWorkspace& scratch,
                     Approach& approach) noexcept {
  if (!finite(request) || request.stroke_time < settings.min_stroke_time ||
      request.stroke_time > settings.max_stroke_time || request.backswing_time < 0.0) {
    return Result::InvalidRequest;
  }
  if (request.from_start_state) {
    const JointLimits& lim = model.limits();
    for (int i = 0; i < kJointCount; ++i) {
      if (request.start_position(i) < lim.lower(i) - 1e-9 ||
          request.start_position(i) > lim.upper(i) + 1e-9 ||
          std::abs(request.start_velocity(i)) > lim.max_velocity(i) * (1.0 + 1e-9)) {
        return Result::InvalidRequest;
      }
    }
  }
  if (geometry::zyzRatesFromAngularVelocity(request.euler_zyz, request.angular_velocity,
                                            approach.stroke_euler_rates) !=
      geometry::EulerStatus::Ok) {
    return Result::InvalidRequest;  // beta = 0 or pi: Euler rates undefined for this omega
  }
  // The start pose and twist: FK of the start joint state.
  const JointVector& q0 = request.from_start_state ? request.start_position : model.ready();
  forwardKinematics(model, q0, scratch.fk);
  const Transform start = scratch.fk.racket;
  Vector3 start_velocity = Vector3::Zero();
  Vector3 start_euler_rates = Vector3::Zero();
  Vector3 start_euler;
  // The start orientation's Euler triple nearest the target's, so the Euler
  // path takes the short way and never wraps by 2 pi.
  geometry::zyzFromRotationNear(start.linear(), request.euler_zyz, start_euler);
  if (request.from_start_state) {
    racketJacobianWorld(scratch.fk, scratch.jacobian);
    const Twist twist = scratch.jacobian * request.start_velocity;
    start_velocity = twist.head<3>();
    // Near beta = 0 the least-squares rates (never NaN); the CLIK removes the rest.
    (void)geometry::zyzRatesFromAngularVelocity(start_euler, twist.tail<3>(), start_euler_rates);
  }
  const double t = request.stroke_time;
  const double tau = request.backswing_time;
  const Vector3 zero = Vector3::Zero();
  const Vector3& ed = approach.stroke_euler_rates;
  RacketPath path;
  if (tau > 0.0 && t >= tau + settings.min_stroke_time) {
    // Backswing: reach p_s - v_s tau / 2 at rest at T - tau, then swing.
    const Vector3 back = request.position - 0.5 * tau * request.linear_velocity;
    const Vector3 back_euler = request.euler_zyz - 0.5 * tau * ed;
    path.position =
        Quintic<Vector3>(start.translation(), start_velocity, zero, back, zero, zero, t - tau);
    path.euler =
        Quintic<Vector3>(start_euler, start_euler_rates, zero, back_euler, zero, zero, t - tau);
    approach.path.add(path, 0.0);
    path.position =
        Quintic<Vector3>(back, zero, zero, request.position, request.linear_velocity, zero, tau);
    path.euler = Quintic<Vector3>(back_euler, zero, zero, request.euler_zyz, ed, zero, tau);
    approach.path.add(path, t - tau);
  } else {
    path.position = Quintic<Vector3>(start.translation(), start_velocity, zero, request.position,
                                     request.linear_velocity, zero, t);
    path.euler =
        Quintic<Vector3>(start_euler, start_euler_rates, zero, request.euler_zyz, ed, zero, t);
    approach.path.add(path, 0.0);
  }
  approach.steps = static_cast<int>(std::ceil(t / settings.clik.period - 1e-9));
  // Follow-through: from the stroke state to rest at p_s + v_s t_f / 2 (and
  // the same for the Euler angles), a quintic with zero end velocity.
  const double tf = settings.follow_through_time;
  path.position =
      Quintic<Vector3>(request.position, request.linear_velocity, zero,
                       request.position + 0.5 * tf * request.linear_velocity, zero, zero, tf);
  path.euler = Quintic<Vector3>(request.euler_zyz, ed, zero, request.euler_zyz + 0.5 * tf * ed,
                                zero, zero, tf);
  approach.path.add(path, t);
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

Matrix3 nearestFaceRotation(const Matrix3& wanted, const Matrix3& reference,
                            bool allow_flip) noexcept {
  // trace(reference^T wanted Rz(psi)) = (M00 + M11) cos psi + (M01 - M10) sin psi + M22
  // is largest at psi = atan2(M01 - M10, M00 + M11); the angle follows from the trace.
  const auto best = [&](const Matrix3& w, double& trace) {
    const Matrix3 m = reference.transpose() * w;
    const double psi = std::atan2(m(0, 1) - m(1, 0), m(0, 0) + m(1, 1));
    Matrix3 turned = w * Eigen::AngleAxisd(psi, Vector3::UnitZ()).toRotationMatrix();
    trace = (reference.transpose() * turned).trace();
    return turned;
  };
  double trace = 0.0;
  Matrix3 same_side = best(wanted, trace);
  if (!allow_flip) return same_side;
  double flipped_trace = 0.0;
  const Matrix3 flipped =
      best(wanted * Eigen::AngleAxisd(M_PI, Vector3::UnitX()).toRotationMatrix(), flipped_trace);
  return flipped_trace > trace ? flipped : same_side;
}

Transform readyRacketPose(const ArmModel& model) noexcept {
  return racketPose(model, model.ready());
}

Result planApproach(const ArmModel& model, const StrokeSettings& settings, StrokeWorkspace& ws,
                    const StrokeRequest& request, JointTrajectory& out) noexcept {
  Approach approach;
  if (const Result r = buildApproach(model, settings, request, ws.clik, approach);
      r != Result::Ok) {
    return r;
  }
  const double dt = settings.clik.period;
  const double first = request.stroke_time - approach.steps * dt;
  out.reset(first, dt);
  ws.diagnostics = StrokeDiagnostics{};
  ws.diagnostics.min_manipulability = 1e300;
  JointVector q = request.from_start_state ? request.start_position : model.ready();
  JointVector qd_prev = request.from_start_state ? request.start_velocity : JointVector::Zero();
  // Samples 0..N, the last one at t = T.
  if (const Result r = trackPath(model, settings, ws, approach.path, first, approach.steps + 1, q,
                                 qd_prev, out, true);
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
    // Valid: planApproach accepted it. Its FK scratch use does not matter here.
    (void)buildApproach(model, settings, request, ws.clik, approach);
    const int steps = static_cast<int>(std::ceil(settings.follow_through_time / dt - 1e-9));
    if (const Result r = trackPath(model, settings, ws, approach.path, request.stroke_time + dt,
                                   steps, q, qd_prev, out, false);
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
