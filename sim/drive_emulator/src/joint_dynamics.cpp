#include "tt/drive_sim/joint_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tt::drive_sim {

double countsPerJointRad(const JointParams& p) noexcept {
  return static_cast<double>(p.counts_per_rev) * p.gear_ratio / (2.0 * std::numbers::pi);
}

JointDynamics::JointDynamics(const JointParams& params) noexcept : p_(params) {
  const double n2 = p_.gear_ratio * p_.gear_ratio;
  inertia_ = p_.motor_inertia_kgm2 + p_.load_inertia_kgm2 / n2;
  // Gains from bandwidths: the velocity loop places the closed-loop pole of
  // J dw/dt = k_t kv (w_cmd - w) at 2 pi f_v; the integrator corner sits a
  // factor 4 below; the position loop is a pure P at 2 pi f_p.
  const double wv = 2.0 * std::numbers::pi * p_.velocity_bandwidth_hz;
  kv_ = inertia_ * wv / p_.torque_constant_nm_per_a;
  ki_ = kv_ * wv / 4.0;
  kp_ = 2.0 * std::numbers::pi * p_.position_bandwidth_hz;
  rad_per_count_ = 2.0 * std::numbers::pi / static_cast<double>(p_.counts_per_rev);
}

void JointDynamics::setJointAngle(double joint_angle) noexcept {
  angle_ = joint_angle * p_.gear_ratio;
  velocity_ = 0;
  link_angle_ = joint_angle;
  link_velocity_ = 0;
  current_ = 0;
  integral_ = 0;
}

void JointDynamics::resetController() noexcept {
  integral_ = 0;
  i2t_ = 0;
}

std::int32_t JointDynamics::positionCounts() const noexcept {
  return static_cast<std::int32_t>(std::floor(angle_ / rad_per_count_));
}
double JointDynamics::velocityCountsPerS() const noexcept {
  return velocity_ / rad_per_count_;
}
double JointDynamics::jointAngle() const noexcept {
  return compliant() ? link_angle_ : angle_ / p_.gear_ratio;
}
double JointDynamics::jointVelocity() const noexcept {
  return compliant() ? link_velocity_ : velocity_ / p_.gear_ratio;
}
double JointDynamics::twist() const noexcept {
  return compliant() ? angle_ / p_.gear_ratio - link_angle_ : 0.0;
}

void JointDynamics::advance(double dt, bool powered, double demand_counts,
                            double feedforward_counts_per_s) noexcept {
  if (dt <= 0) return;
  const auto steps = static_cast<int>(std::ceil(dt / p_.substep_s - 1e-9));
  const double h = dt / steps;
  for (int i = 0; i < steps; ++i) {
    substep(h, powered, demand_counts * rad_per_count_, feedforward_counts_per_s * rad_per_count_);
  }
}

void JointDynamics::substep(double h, bool powered, double demand_rad, double ff_rad_s) noexcept {
  limit_active_ = false;
  double current_cmd = 0;
  if (powered) {
    // The controller sees the quantised encoder, as the drive's firmware does.
    const double measured = static_cast<double>(positionCounts()) * rad_per_count_;
    double w_cmd = kp_ * (demand_rad - measured) + ff_rad_s;
    if (std::abs(w_cmd) > p_.max_motor_speed_rad_s) {
      w_cmd = std::copysign(p_.max_motor_speed_rad_s, w_cmd);
      limit_active_ = true;
    }
    const double e = w_cmd - velocity_;
    current_cmd = kv_ * e + integral_;
    if (std::abs(current_cmd) > p_.peak_current_a) {
      current_cmd = std::copysign(p_.peak_current_a, current_cmd);
      limit_active_ = true;
    } else {
      integral_ += ki_ * e * h;  // conditional integration: no wind-up at the limit
    }
  } else {
    integral_ = 0;
  }
  current_ += (current_cmd - current_) * std::min(1.0, h / p_.current_loop_time_constant_s);
  i2t_ = std::max(0.0, i2t_ + (current_ * current_ - p_.rated_current_a * p_.rated_current_a) * h);

  const bool braked = !powered && p_.brake_when_disabled;
  if (braked) current_ = 0;
  const double motor_torque = p_.torque_constant_nm_per_a * current_;
  if (compliant()) {
    integrateCompliant(h, motor_torque, braked);
  } else {
    integrateRigid(h, motor_torque, braked);
  }
}

namespace {

// Coulomb friction opposes motion but never reverses it within a step
// (stiction holds the shaft when the torque cannot break it free).
double applyCoulomb(double w, double dw_friction) noexcept {
  return std::abs(w) <= dw_friction ? 0.0 : w - std::copysign(dw_friction, w);
}

}  // namespace

void JointDynamics::integrateRigid(double h, double motor_torque, bool braked) noexcept {
  if (braked) {
    velocity_ = 0;
    return;
  }
  const double n = p_.gear_ratio;
  const double viscous = p_.viscous_friction_nms / (n * n) * velocity_;
  const double w = velocity_ + (motor_torque - viscous) / inertia_ * h;
  velocity_ = applyCoulomb(w, p_.coulomb_friction_nm / n / inertia_ * h);
  angle_ += velocity_ * h;
}

void JointDynamics::integrateCompliant(double h, double motor_torque, bool braked) noexcept {
  const double n = p_.gear_ratio;
  const double spring = p_.torsional_stiffness_nm_per_rad * (angle_ / n - link_angle_) +
                        p_.torsional_damping_nms_per_rad * (velocity_ / n - link_velocity_);
  if (braked) {
    velocity_ = 0;
  } else {
    velocity_ += (motor_torque - spring / n) / p_.motor_inertia_kgm2 * h;
    angle_ += velocity_ * h;
  }
  if (p_.load_inertia_kgm2 <= 0) {
    // A massless link follows the gear output.
    link_angle_ = angle_ / n;
    link_velocity_ = velocity_ / n;
    return;
  }
  const double wl = link_velocity_ +
                    (spring - p_.viscous_friction_nms * link_velocity_) / p_.load_inertia_kgm2 * h;
  link_velocity_ = applyCoulomb(wl, p_.coulomb_friction_nm / p_.load_inertia_kgm2 * h);
  link_angle_ += link_velocity_ * h;
}

}  // namespace tt::drive_sim
