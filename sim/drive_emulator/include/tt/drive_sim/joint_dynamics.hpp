// One joint actuator: a brushless motor behind a harmonic drive, with the
// drive's cascaded position/velocity/current controller. Motor-side state
// (rad, rad/s); the joint angle is the motor angle over the gear ratio. The
// encoder sits on the motor shaft and is quantised to whole counts; the
// position loop only ever sees counts, as a real drive does.
//
// Physics (no gravity: the arm pose is not known to a drive). The harmonic
// drive's flexspline is a torsion spring k with damping c between the motor
// (angle q_m, inertia J_m) and the link (angle q_l, inertia J_l):
//   tau_s = k (q_m / N - q_l) + c (w_m / N - w_l)
//   J_m dw_m/dt = k_t i - tau_s / N
//   J_l dw_l/dt = tau_s - b w_l - tau_c sign(w_l)
// With k = 0 the gear is rigid: (J_m + J_l / N^2) dw_m/dt = k_t i - (b / N^2)
// w_m - (tau_c / N) sign(w_m). The current loop is first order:
// di/dt = (i_cmd - i) / tau_i. Semi-implicit Euler at a fixed substep. The
// holding brake acts on the motor shaft.
#pragma once

#include <cstdint>

namespace tt::drive_sim {

struct JointParams {
  double gear_ratio = 100.0;                    // motor revolutions per joint revolution
  std::int64_t counts_per_rev = 4096;           // encoder counts per motor revolution
  double motor_inertia_kgm2 = 3.0e-5;           // rotor + wave generator
  double load_inertia_kgm2 = 0.05;              // joint side
  double viscous_friction_nms = 0.5;            // joint side, N m s / rad
  double coulomb_friction_nm = 0.5;             // joint side
  double torsional_stiffness_nm_per_rad = 0.0;  // flexspline, joint side; 0 = rigid gear
  double torsional_damping_nms_per_rad = 0.0;   // flexspline damping, joint side
  double torque_constant_nm_per_a = 0.05;
  double rated_current_a = 3.0;
  double peak_current_a = 9.0;           // current command limit
  double i2t_limit_a2s = 20.0;           // integral of (i^2 - i_rated^2) before over-current
  double max_motor_speed_rad_s = 600.0;  // velocity command limit
  double current_loop_time_constant_s = 2.0e-4;
  double velocity_bandwidth_hz = 80.0;
  double position_bandwidth_hz = 15.0;
  double substep_s = 1.0e-4;
  bool brake_when_disabled = true;  // holding brake engages when the power stage is off
};

/// Counts per joint radian.
double countsPerJointRad(const JointParams& p) noexcept;

class JointDynamics {
 public:
  explicit JointDynamics(const JointParams& params) noexcept;

  /// Places the joint at rest at `joint_angle` (rad).
  void setJointAngle(double joint_angle) noexcept;

  /// Advances by `dt` seconds (split into substeps). When `powered`, the
  /// controller tracks `demand_counts` with velocity feed-forward
  /// `feedforward_counts_per_s`; otherwise the brake holds or the motor coasts.
  void advance(double dt, bool powered, double demand_counts,
               double feedforward_counts_per_s) noexcept;

  /// Encoder reading, whole counts (object 0x6064).
  [[nodiscard]] std::int32_t positionCounts() const noexcept;
  /// Motor velocity in counts per second (object 0x606C).
  [[nodiscard]] double velocityCountsPerS() const noexcept;
  /// The link's angle and velocity (after the flexspline's twist).
  [[nodiscard]] double jointAngle() const noexcept;
  [[nodiscard]] double jointVelocity() const noexcept;
  /// Twist of the flexspline, motor angle / N - link angle (0 when rigid).
  [[nodiscard]] double twist() const noexcept;
  [[nodiscard]] double current() const noexcept { return current_; }
  /// The i^2 t integral; over-current when above the limit.
  [[nodiscard]] double i2t() const noexcept { return i2t_; }
  [[nodiscard]] bool overCurrent() const noexcept { return i2t_ > p_.i2t_limit_a2s; }
  /// True if the last substep saturated the current or velocity command.
  [[nodiscard]] bool limitActive() const noexcept { return limit_active_; }
  /// Clears the controller's integrator and the i^2 t state (fault reset).
  void resetController() noexcept;
  [[nodiscard]] const JointParams& params() const noexcept { return p_; }

 private:
  void substep(double h, bool powered, double demand_rad, double ff_rad_s) noexcept;
  void integrateRigid(double h, double motor_torque, bool braked) noexcept;
  void integrateCompliant(double h, double motor_torque, bool braked) noexcept;
  [[nodiscard]] bool compliant() const noexcept { return p_.torsional_stiffness_nm_per_rad > 0; }

  JointParams p_;
  double inertia_ = 0;  // total, motor side
  double kp_ = 0;       // 1/s
  double kv_ = 0;       // A per rad/s
  double ki_ = 0;       // A per rad
  double rad_per_count_ = 0;
  double angle_ = 0;          // motor, rad
  double velocity_ = 0;       // motor, rad/s
  double link_angle_ = 0;     // rad, joint side (compliant model only)
  double link_velocity_ = 0;  // rad/s
  double current_ = 0;        // A
  double integral_ = 0;       // A
  double i2t_ = 0;
  bool limit_active_ = false;
};

}  // namespace tt::drive_sim
