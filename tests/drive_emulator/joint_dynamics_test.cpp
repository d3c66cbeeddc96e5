// Motor + harmonic drive + cascaded controller: closed forms for the coast
// down and the current-limited acceleration, limits respected, encoder
// quantisation.
#include "tt/drive_sim/joint_dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace tt::drive_sim {
namespace {

JointParams params() {
  JointParams p;  // the defaults: 100:1, 4096 counts, 9 A peak, 600 rad/s
  return p;
}

double totalInertia(const JointParams& p) {
  return p.motor_inertia_kgm2 + p.load_inertia_kgm2 / (p.gear_ratio * p.gear_ratio);
}

TEST(JointDynamics, CountsPerJointRadianIsGearTimesEncoder) {
  const JointParams p = params();
  EXPECT_DOUBLE_EQ(countsPerJointRad(p), 100.0 * 4096.0 / (2.0 * std::numbers::pi));
}

TEST(JointDynamics, EncoderQuantisesTheMotorAngleToWholeCounts) {
  const JointParams p = params();
  JointDynamics j(p);
  for (double angle : {0.0, 1e-6, 0.0123, -0.0123, 0.5, -1.7, 2.9}) {
    j.setJointAngle(angle);
    const double exact = angle * countsPerJointRad(p);
    EXPECT_EQ(j.positionCounts(), static_cast<std::int32_t>(std::floor(exact))) << angle;
    EXPECT_LT(std::abs(j.positionCounts() - exact), 1.0);
  }
  // Two angles less than one count apart may read the same.
  j.setJointAngle(0.3);
  const std::int32_t a = j.positionCounts();
  j.setJointAngle(0.3 + 0.2 / countsPerJointRad(p));
  EXPECT_LE(j.positionCounts() - a, 1);
}

TEST(JointDynamics, CoastDownMatchesTheClosedForm) {
  JointParams p = params();
  p.brake_when_disabled = false;
  JointDynamics j(p);
  // Spin the motor up under control, then cut the power and compare with
  // J dw/dt = -b' w - c'  =>  w(t) = (w0 + c'/b') exp(-b' t / J) - c'/b'.
  j.advance(0.2, true, 0.0, 100.0 / (2.0 * std::numbers::pi) * 4096.0);
  // Under pure feed-forward the P term pulls back; let the drive run freely.
  JointDynamics free(p);
  free.setJointAngle(0.0);
  // Give it a velocity through a short powered burst toward a far target.
  free.advance(0.02, true, 1e9, 0.0);
  const double w0 = free.jointVelocity() * p.gear_ratio;
  ASSERT_GT(w0, 50.0);
  const double J = totalInertia(p);
  const double b = p.viscous_friction_nms / (p.gear_ratio * p.gear_ratio);
  const double c = p.coulomb_friction_nm / p.gear_ratio;
  // Let the current decay first (a few current-loop time constants).
  free.advance(0.002, false, 0, 0);
  const double w_start = free.jointVelocity() * p.gear_ratio;
  const double t = 0.2;
  free.advance(t, false, 0, 0);
  const double expected = (w_start + c / b) * std::exp(-b * t / J) - c / b;
  EXPECT_NEAR(free.jointVelocity() * p.gear_ratio, expected, 0.005 * w_start);
}

TEST(JointDynamics, CurrentLimitedAccelerationMatchesTorqueOverInertia) {
  const JointParams p = params();
  JointDynamics j(p);
  j.advance(0.005, true, 1e9, 0.0);  // far target: current saturates
  const double w1 = j.jointVelocity() * p.gear_ratio;
  EXPECT_NEAR(std::abs(j.current()), p.peak_current_a, 1e-3);
  EXPECT_TRUE(j.limitActive());
  j.advance(0.010, true, 1e9, 0.0);
  const double w2 = j.jointVelocity() * p.gear_ratio;
  const double J = totalInertia(p);
  const double w_mid = 0.5 * (w1 + w2);
  const double expected =
      (p.torque_constant_nm_per_a * p.peak_current_a - p.coulomb_friction_nm / p.gear_ratio -
       p.viscous_friction_nms / (p.gear_ratio * p.gear_ratio) * w_mid) /
      J;
  EXPECT_NEAR((w2 - w1) / 0.010, expected, 0.01 * expected);
}

TEST(JointDynamics, StepResponseSettlesWithinCurrentAndVelocityLimits) {
  const JointParams p = params();
  JointDynamics j(p);
  const double target = 1.0 * countsPerJointRad(p);  // 1 rad at the joint: 100 rad at the motor
  double max_current = 0;
  double max_speed = 0;
  for (int k = 0; k < 6000; ++k) {  // 0.6 s in 100 us steps
    j.advance(1e-4, true, target, 0.0);
    max_current = std::max(max_current, std::abs(j.current()));
    max_speed = std::max(max_speed, std::abs(j.jointVelocity() * p.gear_ratio));
  }
  EXPECT_LE(max_current, p.peak_current_a + 1e-9);
  EXPECT_LE(max_speed, p.max_motor_speed_rad_s * 1.02);
  EXPECT_GT(max_speed, p.max_motor_speed_rad_s * 0.95);  // the move was speed limited
  EXPECT_NEAR(j.positionCounts(), target, 2.0);
  EXPECT_NEAR(j.jointVelocity(), 0.0, 1e-2);
  EXPECT_FALSE(j.overCurrent());
}

TEST(JointDynamics, TracksARampWithFeedForward) {
  const JointParams p = params();
  JointDynamics j(p);
  const double v = 0.5 * countsPerJointRad(p);  // 0.5 rad/s at the joint
  double demand = 0;
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    demand += v * 1e-4;
    j.advance(1e-4, true, demand, v);
    if (k > 1000) worst = std::max(worst, std::abs(demand - j.positionCounts()));
  }
  EXPECT_LT(worst, 20.0);  // counts, after the start transient
}

TEST(JointDynamics, BrakeHoldsWhenUnpowered) {
  const JointParams p = params();
  JointDynamics j(p);
  j.advance(0.02, true, 1e9, 0.0);
  ASSERT_GT(std::abs(j.jointVelocity()), 0.1);
  j.advance(1e-4, false, 0, 0);
  const std::int32_t held = j.positionCounts();
  j.advance(0.5, false, 0, 0);
  EXPECT_EQ(j.positionCounts(), held);
  EXPECT_EQ(j.jointVelocity(), 0.0);
}

TEST(JointDynamics, SustainedOverloadTripsI2t) {
  JointParams p = params();
  p.peak_current_a = 9.0;
  p.rated_current_a = 3.0;
  p.i2t_limit_a2s = 5.0;
  p.brake_when_disabled = false;
  p.coulomb_friction_nm = 1e6;  // a blocked joint: it cannot move
  JointDynamics j(p);
  double t = 0;
  while (!j.overCurrent() && t < 2.0) {
    j.advance(1e-3, true, 1e9, 0.0);
    t += 1e-3;
  }
  ASSERT_TRUE(j.overCurrent());
  // (9^2 - 3^2) A^2 * t = 5 A^2 s  =>  t = 5 / 72 s, plus the current rise.
  EXPECT_NEAR(t, 5.0 / 72.0, 0.003);
}

}  // namespace
}  // namespace tt::drive_sim

namespace tt::drive_sim {
namespace {

JointParams compliantParams() {
  JointParams p;
  p.torsional_stiffness_nm_per_rad = 1.5e4;
  p.torsional_damping_nms_per_rad = 2.0;
  p.coulomb_friction_nm = 0.0;  // keep the oscillation linear
  p.viscous_friction_nms = 0.5;
  p.load_inertia_kgm2 = 0.05;
  p.substep_s = 2e-5;
  return p;
}

TEST(JointDynamicsCompliant, LinkRingsAtTheSpringFrequencyWhenTheBrakeCatchesIt) {
  const JointParams p = compliantParams();
  JointDynamics j(p);
  j.advance(0.03, true, 1e9, 0.0);  // accelerate hard, twisting the flexspline
  ASSERT_GT(std::abs(j.jointVelocity()), 0.5);
  // Power off: the brake holds the motor; the link oscillates on the spring.
  // Motor fixed: J_l x'' + (c + b) x' + k x = 0.
  std::vector<double> crossings;
  double prev = j.twist();
  double t = 0;
  const double h = 2e-5;
  while (t < 0.3 && crossings.size() < 9) {
    j.advance(h, false, 0, 0);
    t += h;
    const double now = j.twist();
    if ((prev < 0) != (now < 0)) crossings.push_back(t - h * now / (now - prev));
    prev = now;
  }
  ASSERT_GE(crossings.size(), 9u);
  const double period = (crossings[8] - crossings[0]) / 4.0;
  const double k = p.torsional_stiffness_nm_per_rad;
  const double c = p.torsional_damping_nms_per_rad + p.viscous_friction_nms;
  const double wn = std::sqrt(k / p.load_inertia_kgm2);
  const double zeta = c / (2.0 * std::sqrt(k * p.load_inertia_kgm2));
  const double expected = 2.0 * std::numbers::pi / (wn * std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(period, expected, 0.01 * expected);
}

TEST(JointDynamicsCompliant, AStiffFlexsplineBehavesLikeTheRigidGear) {
  JointParams rigid = compliantParams();
  rigid.torsional_stiffness_nm_per_rad = 0.0;
  JointParams stiff = compliantParams();
  stiff.torsional_stiffness_nm_per_rad = 1e6;
  stiff.torsional_damping_nms_per_rad = 200.0;
  JointDynamics a(rigid);
  JointDynamics b(stiff);
  const double target = 0.3 * countsPerJointRad(rigid);
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    a.advance(1e-4, true, target, 0.0);
    b.advance(1e-4, true, target, 0.0);
    worst = std::max(worst, std::abs(a.jointAngle() - b.jointAngle()));
  }
  EXPECT_LT(worst, 2e-3);  // rad, over a 0.3 rad move
  EXPECT_NEAR(b.positionCounts(), target, 3.0);
  EXPECT_NEAR(b.twist(), 0.0, 1e-5);  // at rest, no torque through the spring
}

TEST(JointDynamicsCompliant, CascadeStaysStableOnTheCompliantLinkAndSettles) {
  for (double load : {0.005, 0.05, 0.3}) {
    JointParams p = compliantParams();
    p.load_inertia_kgm2 = load;
    p.torsional_damping_nms_per_rad = 5.0;
    p.coulomb_friction_nm = 0.5;
    JointDynamics j(p);
    const double target = 0.2 * countsPerJointRad(p);
    for (int k = 0; k < 10000; ++k) j.advance(1e-4, true, target, 0.0);
    EXPECT_NEAR(j.positionCounts(), target, 3.0) << "load " << load;
    EXPECT_NEAR(j.jointAngle(), 0.2, 1e-3) << "load " << load;
    EXPECT_NEAR(j.jointVelocity(), 0.0, 1e-3) << "load " << load;
  }
}

}  // namespace
}  // namespace tt::drive_sim
