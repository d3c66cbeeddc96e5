#include "tt/kinematics/clik.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "tt/geometry/pose.hpp"
#include "tt/kinematics/comfort.hpp"

namespace tt::kinematics {

void jointVelocityBounds(const ArmModel& model, const JointVector& q, const JointVector& qd_prev,
                         double period, JointVector& lower, JointVector& upper) noexcept {
  const JointLimits& lim = model.limits();
  for (int i = 0; i < kJointCount; ++i) {
    const double room_up = std::max(0.0, lim.upper(i) - q(i));
    const double room_down = std::max(0.0, q(i) - lim.lower(i));
    // Never cross a limit within this period, and keep the speed toward a
    // limit low enough to brake before it at the acceleration limit in 3 ms
    // steps: braking from v = n a dt covers at most a dt^2 (n + 1/2)^2 / 2, so
    // v <= a dt (sqrt(2 room / (a dt^2)) - 1/2). If v obeys this bound, v - a dt
    // obeys it one step later: braking stays feasible (position limit first).
    const double a_dt = lim.max_acceleration(i) * period;
    const auto brake = [&](double room) {
      return a_dt * std::max(0.0, std::sqrt(2.0 * room / (a_dt * period)) - 0.5);
    };
    // Far from a limit the braking bound is above the velocity limit: skip its sqrt.
    const double far = lim.max_velocity(i) *
                       (lim.max_velocity(i) / (2.0 * lim.max_acceleration(i)) + 2.0 * period);
    const double pos_hi =
        room_up > far ? room_up / period : std::min(room_up / period, brake(room_up));
    const double pos_lo =
        -(room_down > far ? room_down / period : std::min(room_down / period, brake(room_down)));
    const double vel_hi = std::min(lim.max_velocity(i), pos_hi);
    const double vel_lo = std::max(-lim.max_velocity(i), pos_lo);
    const double hi = std::min(vel_hi, qd_prev(i) + a_dt);
    const double lo = std::max(vel_lo, qd_prev(i) - a_dt);
    if (lo <= hi) {
      lower(i) = lo;
      upper(i) = hi;
    } else {
      // The acceleration bound cannot be met together with the position
      // bound: the position limit wins (the arm must not hit its stop), with
      // the speed change kept as small as possible.
      lower(i) = upper(i) = std::clamp(qd_prev(i), vel_lo, std::max(vel_lo, vel_hi));
    }
  }
}

JointVector nullSpaceVelocity(const ArmModel& model, const ClikSettings& settings,
                              const JointVector& q) noexcept {
  // lambda = -k rho I with rho = mean(range_i^2) / 2: a scalar gain, so the
  // projected step is a descent direction of phi, (I - J+J) is a symmetric
  // projector and grad^T (I - J+J) grad >= 0. rho turns the normalised
  // gradient back into rad/s: near ready each joint relaxes at about rate k.
  const double rho = 0.5 * (model.limits().upper - model.limits().lower).array().square().mean();
  const JointVector grad =
      comfortGradient(model, q) +
      settings.limit_gain * limitBarrierGradient(model, q, settings.limit_margin_fraction);
  return -settings.null_space_gain * rho * grad;
}

namespace {

// Largest excess of qd over [lower, upper] among free joints, relative to each
// joint's span; -1 when all are inside.
int worstViolation(const JointVector& qd, const JointVector& free, const JointVector& lower,
                   const JointVector& upper) noexcept {
  int worst = -1;
  double worst_excess = 1e-12;
  for (int i = 0; i < kJointCount; ++i) {
    if (free(i) == 0.0) {
      continue;
    }
    const double span = std::max(upper(i) - lower(i), 1e-9);
    const double excess = std::max(qd(i) - upper(i), lower(i) - qd(i)) / span;
    if (excess > worst_excess) {
      worst_excess = excess;
      worst = i;
    }
  }
  return worst;
}

// Largest s in [0, 1] with base + s * step inside [lower, upper] (base inside).
double feasibleScale(const JointVector& base, const JointVector& step, const JointVector& lower,
                     const JointVector& upper) noexcept {
  double s = 1.0;
  for (int i = 0; i < kJointCount; ++i) {
    if (step(i) > 1e-15) {
      s = std::min(s, std::max(0.0, (upper(i) - base(i)) / step(i)));
    } else if (step(i) < -1e-15) {
      s = std::min(s, std::max(0.0, (lower(i) - base(i)) / step(i)));
    }
  }
  return s;
}

}  // namespace

Result solveRedundant(const ClikSettings& settings, const Jacobian& jacobian, const Twist& sdot,
                      const JointVector& null_velocity, const JointVector& lower,
                      const JointVector& upper, ClikWorkspace& ws, JointVector& qd) noexcept {
  JointVector free = JointVector::Ones();  // 1: joint solves the task, 0: held at a bound
  JointVector held = JointVector::Zero();  // velocities of the held joints
  bool damped = false;
  ws.saturated_joints = 0;
  for (int pass = 0; pass <= kJointCount; ++pass) {
    const Jacobian j_free = pass == 0 ? jacobian : Jacobian(jacobian * free.asDiagonal());
    Eigen::Matrix<double, 6, 6> a = j_free * j_free.transpose();
    // Cholesky of J J^T: det = prod(diag L)^2 gives the manipulability for free.
    Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(a);
    double w = 0.0;
    if (llt.info() == Eigen::Success) {
      w = llt.matrixLLT().diagonal().prod();
    }
    if (pass == 0) {
      ws.manipulability = w;
    }
    double mu_sq = 0.0;
    if (w < settings.damping_manipulability) {
      const double ratio = 1.0 - w / settings.damping_manipulability;
      // Fewer than 6 free joints make the 6x6 system singular: some damping always.
      mu_sq = std::max(settings.max_damping * settings.max_damping * ratio * ratio, 1e-12);
      a.diagonal().array() += mu_sq;
      llt.compute(a);
      damped = true;
    }
    ws.damping = mu_sq;
    const JointVector z = free.cwiseProduct(null_velocity);
    // Task and null space together in one solve: qd = held + z + J_f^T A^-1 (sdot - J held - J_f
    // z).
    const Twist task_rhs = sdot - jacobian * held;
    const JointVector full = held + z + j_free.transpose() * llt.solve(task_rhs - j_free * z);
    const int worst = worstViolation(full, free, lower, upper);
    if (worst < 0) {
      qd = full;
      break;
    }
    // Out of bounds: split task and null-space parts, so the optional
    // null-space motion is scaled down before any joint is held.
    const JointVector task = held + j_free.transpose() * llt.solve(task_rhs);
    if (worstViolation(task, free, lower, upper) < 0) {
      const JointVector null_part = full - task;
      qd = task + feasibleScale(task, null_part, lower, upper) * null_part;
      break;
    }
    qd = full;
    free(worst) = 0.0;
    held(worst) = std::clamp(full(worst), lower(worst), upper(worst));
    ++ws.saturated_joints;
  }
  // Safety net: whatever the solve gave, the command stays inside the bounds.
  qd = qd.cwiseMax(lower).cwiseMin(upper);
  if (!qd.allFinite()) {
    qd = held;
  }
  if (ws.saturated_joints > 0) {
    return Result::Limited;
  }
  return damped ? Result::Damped : Result::Ok;
}

Result clikStep(const ArmModel& model, const ClikSettings& settings, ClikWorkspace& ws,
                const ClikTarget& target, const JointVector& q, const JointVector& qd_prev,
                JointVector& qd) noexcept {
  forwardKinematics(model, q, ws.fk);
  racketJacobianWorld(ws.fk, ws.jacobian);
  ws.error.head<3>() = target.position - ws.fk.racket.translation();
  ws.error.tail<3>() = geometry::orientationError(target.rotation, ws.fk.racket.linear());
  Twist sdot = target.velocity;
  sdot.head<3>() += settings.position_gain * ws.error.head<3>();
  sdot.tail<3>() += settings.orientation_gain * ws.error.tail<3>();
  JointVector lower;
  JointVector upper;
  jointVelocityBounds(model, q, qd_prev, settings.period, lower, upper);
  return solveRedundant(settings, ws.jacobian, sdot, nullSpaceVelocity(model, settings, q), lower,
                        upper, ws, qd);
}

Result solvePose(const ArmModel& model, const ClikSettings& clik, const PoseIkSettings& settings,
                 ClikWorkspace& ws, const Transform& target, const JointVector& seed,
                 JointVector& q) noexcept {
  if (!target.matrix().allFinite() || !seed.allFinite()) {
    return Result::InvalidRequest;
  }
  // A target whose linear part is not a rotation has no pose to converge to
  // (a zero axis once gave a 40 degree "Ok").
  const Eigen::Matrix3d& r = target.linear();
  if (!(r.transpose() * r).isIdentity(1e-9) || r.determinant() < 0.0) {
    return Result::InvalidRequest;
  }
  q = seed.cwiseMax(model.limits().lower).cwiseMin(model.limits().upper);
  const Vector3 shoulder = model.shoulderInWorld().translation();
  if ((target.translation() - shoulder).norm() > model.reach()) {
    return Result::Unreachable;
  }
  const JointLimits& lim = model.limits();
  double best_error = 1e300;
  int stalled = 0;
  for (int it = 0; it < settings.max_iterations; ++it) {
    forwardKinematics(model, q, ws.fk);
    racketJacobianWorld(ws.fk, ws.jacobian);
    ws.error.head<3>() = target.translation() - ws.fk.racket.translation();
    ws.error.tail<3>() = geometry::orientationError(target.linear(), ws.fk.racket.linear());
    const double pos_err = ws.error.head<3>().norm();
    const double rot_err = ws.error.tail<3>().norm();
    // Per iteration "period" 1: the step is a (damped) Newton step on the pose
    // error, inside the joint limits, plus a fraction of the comfort step.
    const JointVector lower = (lim.lower - q).cwiseMax(-settings.max_joint_step);
    const JointVector upper = (lim.upper - q).cwiseMin(settings.max_joint_step);
    const JointVector z =
        settings.null_space_step / clik.null_space_gain * nullSpaceVelocity(model, clik, q);
    JointVector step;
    solveRedundant(clik, ws.jacobian, ws.error, z, lower, upper, ws, step);
    q = (q + step).cwiseMax(lim.lower).cwiseMin(lim.upper);
    const bool pose_ok =
        pos_err < settings.position_tolerance && rot_err < settings.orientation_tolerance;
    if (pose_ok && step.norm() < settings.null_space_tolerance) {
      return Result::Ok;
    }
    const double err = pos_err + 0.1 * rot_err;
    if (err < 0.999 * best_error) {
      best_error = err;
      stalled = 0;
    } else if (!pose_ok && ++stalled > 40) {
      return Result::Unreachable;  // the error stopped decreasing far from the target
    }
  }
  forwardKinematics(model, q, ws.fk);
  const bool pose_ok =
      (target.translation() - ws.fk.racket.translation()).norm() < settings.position_tolerance &&
      geometry::orientationError(target.linear(), ws.fk.racket.linear()).norm() <
          settings.orientation_tolerance;
  return pose_ok ? Result::Ok : Result::NotConverged;
}

}  // namespace tt::kinematics
