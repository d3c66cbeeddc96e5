#include "tt/kinematics/clik.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <random>

#include "test_model.hpp"
#include "tt/geometry/pose.hpp"
#include "tt/kinematics/comfort.hpp"

namespace tt::kinematics {
namespace {

// Configurations well inside the limits and away from singularities, where
// the undamped pseudoinverse is used.
JointVector regularConfiguration(const ArmModel& model, const ClikSettings& settings,
                                 std::mt19937& rng) {
  ClikWorkspace ws;
  for (;;) {
    const JointVector q = testing::randomConfiguration(model, rng, 0.4);
    forwardKinematics(model, q, ws.fk);
    racketJacobianWorld(ws.fk, ws.jacobian);
    const double w = std::sqrt((ws.jacobian * ws.jacobian.transpose()).determinant());
    if (w > 3.0 * settings.damping_manipulability) {
      return q;
    }
  }
}

TEST(Comfort, CostIsZeroAtReadyAndGradientMatchesFiniteDifferences) {
  const ArmModel& model = testing::defaultArm();
  EXPECT_EQ(comfortCost(model, model.ready()), 0.0);
  std::mt19937 rng(2);
  for (int k = 0; k < 50; ++k) {
    const JointVector q = testing::randomConfiguration(model, rng);
    const JointVector grad = comfortGradient(model, q);
    for (int i = 0; i < kJointCount; ++i) {
      JointVector qp = q;
      JointVector qm = q;
      qp(i) += 1e-6;
      qm(i) -= 1e-6;
      EXPECT_NEAR(grad(i), (comfortCost(model, qp) - comfortCost(model, qm)) / 2e-6, 1e-7);
    }
    // The exact formula: sum ((q - q_r) / (max - min))^2.
    const JointVector range = model.limits().upper - model.limits().lower;
    EXPECT_NEAR(comfortCost(model, q), ((q - model.ready()).array() / range.array()).square().sum(),
                1e-15);
  }
}

TEST(Clik, PureNullSpaceMotionKeepsTheRacketStillAndLowersComfortCost) {
  const ArmModel& model = testing::defaultArm();
  const ClikSettings settings;
  std::mt19937 rng(17);
  ClikWorkspace ws;
  const JointVector wide_lo = JointVector::Constant(-100.0);
  const JointVector wide_hi = JointVector::Constant(100.0);
  for (int k = 0; k < 200; ++k) {
    const JointVector q = regularConfiguration(model, settings, rng);
    forwardKinematics(model, q, ws.fk);
    racketJacobianWorld(ws.fk, ws.jacobian);
    const JointVector z = nullSpaceVelocity(model, settings, q);
    JointVector qd;
    ASSERT_EQ(solveRedundant(settings, ws.jacobian, Twist::Zero(), z, wide_lo, wide_hi, ws, qd),
              Result::Ok);
    EXPECT_LT((ws.jacobian * qd).norm(), 1e-9 * std::max(1.0, qd.norm())) << k;
    EXPECT_LT(comfortGradient(model, q).dot(qd), 0.0) << k;
  }
}

TEST(Clik, NullSpaceMotionOverManyStepsHoldsThePoseWhilePhiFalls) {
  const ArmModel& model = testing::defaultArm();
  const ClikSettings settings;
  std::mt19937 rng(5);
  ClikWorkspace ws;
  for (int k = 0; k < 10; ++k) {
    JointVector q = regularConfiguration(model, settings, rng);
    const Transform start = racketPose(model, q);
    ClikTarget target;
    target.position = start.translation();
    target.rotation = start.linear();
    const double phi0 = comfortCost(model, q);
    JointVector qd_prev = JointVector::Zero();
    for (int step = 0; step < 300; ++step) {
      JointVector qd;
      clikStep(model, settings, ws, target, q, qd_prev, qd);
      q += qd * settings.period;
      qd_prev = qd;
    }
    const Transform end = racketPose(model, q);
    // Explicit Euler integration drifts by O(dt^2) per step; the CLIK feedback
    // holds the racket within a few micrometres over 0.9 s of self-motion.
    EXPECT_LT((end.translation() - start.translation()).norm(), 1e-5);
    EXPECT_LT(geometry::orientationError(start.linear(), end.linear()).norm(), 1e-5);
    EXPECT_LT(comfortCost(model, q), phi0);
    EXPECT_TRUE(model.withinLimits(q));
  }
}

TEST(Clik, TracksATwistExactlyWhenNoBoundIsActive) {
  const ArmModel& model = testing::defaultArm();
  const ClikSettings settings;
  std::mt19937 rng(23);
  ClikWorkspace ws;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const JointVector wide_lo = JointVector::Constant(-1e3);
  const JointVector wide_hi = JointVector::Constant(1e3);
  for (int k = 0; k < 100; ++k) {
    const JointVector q = regularConfiguration(model, settings, rng);
    forwardKinematics(model, q, ws.fk);
    racketJacobianWorld(ws.fk, ws.jacobian);
    Twist sdot;
    sdot << u(rng), u(rng), u(rng), u(rng), u(rng), u(rng);
    JointVector qd;
    ASSERT_EQ(solveRedundant(settings, ws.jacobian, sdot, nullSpaceVelocity(model, settings, q),
                             wide_lo, wide_hi, ws, qd),
              Result::Ok);
    EXPECT_LT((ws.jacobian * qd - sdot).norm(), 1e-10);
    // Without null-space motion the answer is the Moore-Penrose pseudoinverse.
    JointVector qd_min;
    solveRedundant(settings, ws.jacobian, sdot, JointVector::Zero(), wide_lo, wide_hi, ws, qd_min);
    const JointVector pinv = ws.jacobian.completeOrthogonalDecomposition().pseudoInverse() * sdot;
    EXPECT_LT((qd_min - pinv).norm(), 1e-9);
  }
}

TEST(Clik, HoldsAJointAtItsBoundAndSolvesTheTaskWithTheOthers) {
  const ArmModel& model = testing::defaultArm();
  const ClikSettings settings;
  std::mt19937 rng(31);
  ClikWorkspace ws;
  const JointVector q = regularConfiguration(model, settings, rng);
  forwardKinematics(model, q, ws.fk);
  racketJacobianWorld(ws.fk, ws.jacobian);
  Twist sdot;
  sdot << 0.3, -0.2, 0.1, 0.5, -0.4, 0.2;
  JointVector lo = JointVector::Constant(-1e3);
  JointVector hi = JointVector::Constant(1e3);
  JointVector free_qd;
  solveRedundant(settings, ws.jacobian, sdot, JointVector::Zero(), lo, hi, ws, free_qd);
  // Cap the joint that moves most at half its free speed.
  int j = 0;
  free_qd.cwiseAbs().maxCoeff(&j);
  hi(j) = 0.5 * std::abs(free_qd(j));
  lo(j) = -hi(j);
  JointVector qd;
  EXPECT_EQ(solveRedundant(settings, ws.jacobian, sdot, JointVector::Zero(), lo, hi, ws, qd),
            Result::Limited);
  EXPECT_NEAR(std::abs(qd(j)), hi(j), 1e-12);
  // Six joints remain for a 6-D task: still met (up to the tiny forced damping).
  EXPECT_LT((ws.jacobian * qd - sdot).norm(), 1e-4);
}

TEST(PoseIk, RoundTripsRandomPoses) {
  const ArmModel& model = testing::defaultArm();
  const ClikSettings clik;
  const PoseIkSettings settings;
  std::mt19937 rng(99);
  std::normal_distribution<double> noise(0.0, 0.15);
  ClikWorkspace ws;
  int solved = 0;
  constexpr int kTrials = 200;
  for (int k = 0; k < kTrials; ++k) {
    const JointVector truth = testing::randomConfiguration(model, rng, 0.2);
    const Transform pose = racketPose(model, truth);
    JointVector seed = truth;
    for (int i = 0; i < kJointCount; ++i) {
      seed(i) += noise(rng);
    }
    JointVector q;
    const Result r = solvePose(model, clik, settings, ws, pose, seed, q);
    ASSERT_TRUE(model.withinLimits(q));
    if (r == Result::Ok) {
      ++solved;
      const Transform back = racketPose(model, q);
      EXPECT_LT((back.translation() - pose.translation()).norm(), 1e-7);
      EXPECT_LT(geometry::orientationError(pose.linear(), back.linear()).norm(), 1e-7);
    }
  }
  EXPECT_GE(solved, kTrials * 9 / 10);
}

TEST(PoseIk, ChoosesTheComfortableRedundancyFromAnUncomfortableSeed) {
  const ArmModel& model = testing::defaultArm();
  const ClikSettings clik;
  const PoseIkSettings settings;
  ClikWorkspace ws;
  // The ready racket pose, seeded from a posture displaced along the self-motion.
  const Transform pose = racketPose(model, model.ready());
  JointVector seed = model.ready();
  seed(0) += 0.3;
  seed(2) -= 0.3;
  JointVector q;
  ASSERT_EQ(solvePose(model, clik, settings, ws, pose, seed, q), Result::Ok);
  EXPECT_LT(comfortCost(model, q), 1e-8);  // back to the ready posture, phi = 0
  EXPECT_LT((q - model.ready()).norm(), 1e-3);
}

TEST(PoseIk, ReportsUnreachablePoses) {
  const ArmModel& model = testing::defaultArm();
  ClikWorkspace ws;
  JointVector q;
  Transform far = Transform::Identity();
  far.translation() = model.shoulderInWorld().translation() + Vector3(-2.0, 0.0, 0.0);
  EXPECT_EQ(solvePose(model, ClikSettings{}, PoseIkSettings{}, ws, far, model.ready(), q),
            Result::Unreachable);
  Transform nan = Transform::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_EQ(solvePose(model, ClikSettings{}, PoseIkSettings{}, ws, nan, model.ready(), q),
            Result::InvalidRequest);
  // A linear part that is no rotation (an angle-axis about a zero axis, a
  // reflection): refused, not converged to some other orientation.
  const Transform reachable = racketPose(model, model.ready());
  Transform skewed = reachable;
  skewed.linear() = Eigen::AngleAxisd(0.5, Vector3::Zero()).toRotationMatrix();
  EXPECT_EQ(solvePose(model, ClikSettings{}, PoseIkSettings{}, ws, skewed, model.ready(), q),
            Result::InvalidRequest);
  Transform mirrored = reachable;
  mirrored.linear().col(2) *= -1.0;
  EXPECT_EQ(solvePose(model, ClikSettings{}, PoseIkSettings{}, ws, mirrored, model.ready(), q),
            Result::InvalidRequest);
  EXPECT_EQ(solvePose(model, ClikSettings{}, PoseIkSettings{}, ws, reachable, model.ready(), q),
            Result::Ok);
}

// Singular postures: stretched elbow, aligned wrist axes (theta6 = 0 puts
// joints 5 and 7 on one line), aligned shoulder axes (theta2 = 0).
TEST(Clik, SingularConfigurationsGiveNoNaNAndNoSpeedSpike) {
  const ArmModel& model = testing::defaultArm();
  const ClikSettings settings;
  const JointLimits& lim = model.limits();
  JointVector stretched = model.ready();
  stretched(3) = 0.0;
  JointVector wrist = model.ready();
  wrist(5) = 0.0;
  JointVector shoulder = model.ready();
  shoulder(1) = 0.0;
  JointVector all = JointVector::Zero();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const JointVector& start : {stretched, wrist, shoulder, all}) {
    for (int trial = 0; trial < 20; ++trial) {
      JointVector q = start;
      const Transform pose = racketPose(model, q);
      ClikTarget target;
      target.position = pose.translation();
      target.rotation = pose.linear();
      // Includes motions the singular arm cannot make (e.g. radially outward).
      target.velocity << u(rng), u(rng), u(rng), 3 * u(rng), 3 * u(rng), 3 * u(rng);
      JointVector qd_prev = JointVector::Zero();
      ClikWorkspace ws;
      for (int step = 0; step < 60; ++step) {
        JointVector qd;
        clikStep(model, settings, ws, target, q, qd_prev, qd);
        ASSERT_TRUE(qd.allFinite());
        EXPECT_TRUE((qd.cwiseAbs().array() <= lim.max_velocity.array() + 1e-12).all());
        EXPECT_TRUE(((qd - qd_prev).cwiseAbs().array() <=
                     lim.max_acceleration.array() * settings.period + 1e-9)
                        .all())
            << step << "\n q " << q.transpose() << "\n qd " << qd.transpose() << "\n prev "
            << qd_prev.transpose();
        q += qd * settings.period;
        ASSERT_TRUE(model.withinLimits(q, 1e-12));
        target.position += target.velocity.head<3>() * settings.period;
        qd_prev = qd;
      }
    }
  }
}

TEST(Clik, NeverCrossesAJointLimit) {
  const ArmModel& model = testing::defaultArm();
  const ClikSettings settings;
  ClikWorkspace ws;
  // Pull the racket far away fast from every joint sitting at a limit.
  for (int joint = 0; joint < kJointCount; ++joint) {
    for (const bool upper : {false, true}) {
      JointVector q = model.ready();
      q(joint) = upper ? model.limits().upper(joint) : model.limits().lower(joint);
      ClikTarget target;
      const Transform pose = racketPose(model, q);
      target.position = pose.translation() + Vector3(0.5, -0.5, 0.5);
      target.rotation = pose.linear();
      JointVector qd_prev = JointVector::Zero();
      for (int step = 0; step < 100; ++step) {
        JointVector qd;
        clikStep(model, settings, ws, target, q, qd_prev, qd);
        q += qd * settings.period;
        ASSERT_TRUE(model.withinLimits(q, 1e-12)) << joint << " " << step;
        qd_prev = qd;
      }
    }
  }
}

TEST(Clik, VelocityBoundsRespectBrakingDistance) {
  const ArmModel& model = testing::defaultArm();
  const JointLimits& lim = model.limits();
  JointVector q = model.ready();
  q(3) = lim.lower(3) + 0.01;  // elbow 10 mrad from straight
  JointVector lower, upper;
  jointVelocityBounds(model, q, JointVector::Zero(), 0.003, lower, upper);
  // Can brake from that speed at max acceleration within 10 mrad.
  EXPECT_LE(lower(3) * lower(3), 2.0 * lim.max_acceleration(3) * 0.01 + 1e-12);
  // ...also in 3 ms steps: simulate the braking.
  double v = -lower(3);
  double travelled = 0.0;
  while (v > 0.0) {
    travelled += v * 0.003;
    v -= lim.max_acceleration(3) * 0.003;
  }
  EXPECT_LE(travelled, 0.01 + 1e-12);
  EXPECT_GE(lower(3), -0.01 / 0.003 - 1e-12);
  // From rest a joint can only speed up by a * dt.
  EXPECT_NEAR(upper(0), lim.max_acceleration(0) * 0.003, 1e-12);
}

}  // namespace
}  // namespace tt::kinematics
