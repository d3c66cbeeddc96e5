// The closed loop in one process (tt::rally::RallySim): serves of
// config/world.yaml, 1 mm observation noise and 10 ms vision latency, the
// pipeline, the servo loop on the SimBus with the emulated drives, scored by
// sim/world's contact model from the measured joints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "tt/ball/trajectory.hpp"
#include "tt/kinematics/collision.hpp"
#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/pipeline/strike_candidates.hpp"
#include "tt/pipeline/stroke_builder.hpp"
#include "tt/rally/feasibility_map.hpp"
#include "tt/rally/rally.hpp"
#include "tt/world/ball_states.hpp"

namespace tt::rally {
namespace {

RallySettings settings() {
  RallySettings s;
  s.config_dir = TT_CONFIG_DIR;
  s.noise_seed = 7;
  // The pipeline's own accuracy (issue 7's figures): the ball flies by the
  // robot's model, as those figures were measured. The world's own physics
  // (issue 12) is the rally's referee: tt_rally_sim_tests and the main job.
  s.same_physics = true;
  return s;
}

TEST(PipelineClosedLoop, ReachableServesAreHitAndReturnedOntoTheOpponentsHalf) {
  const RallySim sim(settings());
  int reachable = 0;
  for (int i = 0; i < 4; ++i) {
    const ServeRun run = sim.play(i);
    SCOPED_TRACE(describe(run));
    ASSERT_FALSE(run.servo_stopped) << run.stop_reason;
    ASSERT_TRUE(run.outcome.has_feedback);
    if (!run.outcome.reachable) continue;
    ++reachable;
    EXPECT_EQ(run.counters.struck, 1U);
    ASSERT_TRUE(run.outcome.hit());
    EXPECT_TRUE(run.outcome.returned());
    std::printf("[ figure ] serve %d: intercept %.2f mm, racket to plan %.2f mm\n", i,
                1e3 * run.outcome.contact.hit->offset, 1e3 * run.racket_to_plan_m);
    // Where the face met the ball, from its centre: the estimator's error
    // at the commit time plus the drives' tracking. Issue 7's 5 mm goal is
    // a median over the aimed launcher's serves; on these real balls single
    // serves measure 3.3-10.4 mm (racket to plan 5.9-15.2 mm), so a single
    // serve is bounded at twice the worst.
    EXPECT_LT(run.outcome.contact.hit->offset, 0.02);
    // The measured racket at the strike is near the planned one (servo lead
    // and the drives' following lag).
    EXPECT_LT(run.racket_to_plan_m, 0.03);
    // run.strike_time_error_s is measured against the crossing of x = 1.25 m;
    // the shipped pipeline.yaml strikes on any plane of its window (issue
    // 11), so the truth is the crossing of the nearest plane in time (the
    // crossings are 0.1 m, >= 18 ms, apart).
    const double planned = run.serve.at_stroke_plane.t + run.strike_time_error_s;
    const estimation::PathRequest window =
        pipeline::pathRequest(sim.pipelineConfig(), 1.25, 2.0, 1);
    double nearest = 1e9;
    for (int k = 0; k < window.planes; ++k) {
      ball::BallState b = run.serve.launch;
      ball::FlyOptions fly;
      fly.plane_x = estimation::pathPlaneX(window, k);
      fly.t_end = b.t + 3.0;
      while (ball::flyToNextEvent(sim.models().ball.model, b, fly) ==
             ball::FlightEvent::kTableBounce) {
      }
      if (std::abs(b.position.x() - fly.plane_x) < 1e-9) {
        nearest = std::min(nearest, std::abs(planned - b.t));
      }
    }
    // Within 15 ms of the ball's arrival at one plane (measured up to 10.5 ms
    // with ball.yaml's spin bounce law, whose prediction before the bounce
    // carries the spin's uncertainty; the crossings are >= 18 ms apart).
    EXPECT_LT(nearest, 0.015);
    // After the return the arm rests at the ready posture nearest its
    // contact posture (config/pipeline.yaml's forehand and backhand).
    const auto& last = run.joints.back().q;
    const auto& end =
        pipeline::nearestReady(sim.pipelineConfig(), sim.arm(), run.last_stroke.stroke_position);
    for (int j = 0; j < 7; ++j) EXPECT_NEAR(last[j], end[j], 0.01) << "joint " << j + 1;
  }
  EXPECT_GE(reachable, 3);
}

TEST(PipelineClosedLoop, AStrokeBeyondTheLimitsLeavesTheArmAtReady) {
  RallySim sim(settings());
  sim.pipelineConfig().approach_time_s = 0.15;  // far too little time for any stroke
  sim.pipelineConfig().backswing_time_s = 0.0;
  const ServeRun run = sim.play(0);
  ASSERT_FALSE(run.servo_stopped) << run.stop_reason;
  EXPECT_EQ(run.counters.struck, 0U);
  EXPECT_EQ(run.counters.limits, 1U);
  EXPECT_FALSE(run.outcome.hit());
  // The arm waits where the rally put it before the launch: the first ready posture.
  const auto& ready = sim.pipelineConfig().ready_postures[0];
  for (const auto& j : run.joints)
    for (int k = 0; k < 7; ++k) ASSERT_NEAR(j.q[k], ready[k], 2e-3);
}

TEST(PipelineClosedLoop, FeasibilityMapCoversTheForehandRegionAndTheBackhandSide) {
  // Issue 11 made the far side playable on purpose: left of the shoulder
  // (y < 0) is a backhand (the face may flip, the arm angle and roll are
  // free, the home ready posture in front of the body), no longer a hole in
  // the map. The map of the pipeline's own stages (rally/feasibility_map.hpp)
  // over y -0.50..0.55 m, z 0.25..0.50 m.
  const RallySim sim(settings());
  FeasibilityMapSettings fs;
  fs.y_min = -0.50;
  fs.y_max = 0.55;
  fs.z_min = 0.25;
  fs.z_max = 0.50;
  fs.incoming_velocity = meanIncomingVelocity(sim, 4);
  const FeasibilityMap map = computeFeasibilityMap(sim, fs);
  ASSERT_EQ(map.rows, 6);
  ASSERT_EQ(map.cols, 22);
  int backhand = 0;
  int forehand = 0;
  for (const FeasibilityCell& cell : map.cells) {
    EXPECT_TRUE(cell.feasible == 0U || cell.reachable);
    if (cell.feasible == 0U) continue;
    (cell.y < 0.0 ? backhand : forehand) += 1;
  }
  const std::string text = formatFeasibilityMap(map);
  // The right corner, where world.yaml's launcher serves go.
  EXPECT_NE(map.cells[static_cast<std::size_t>(map.cols) - 1].feasible, 0U) << text;
  EXPECT_GE(forehand, 10) << text;
  EXPECT_GE(backhand, 5) << text;
  EXPECT_NE(text.find("coverage: "), std::string::npos) << text;
}

TEST(PipelineClosedLoop, ReadySearchRanksCollisionFreePosturesAtTheirRacketPositions) {
  // Two racket positions: the shipped home's, and one beyond the reach (no
  // candidate). Four balls of world.yaml's source (the launcher without the
  // shared data).
  const RallySim sim(settings());
  ReadySearchSettings rs;
  const double home_y = -0.35 + 0.15;  // the grid value of tt_rally_sim --ready-search
  rs.racket_positions = {ball::Vec3(1.25, home_y, 0.40), ball::Vec3(0.3, -1.2, 1.6)};
  const auto balls = world::planIncoming(sim.world(), 4).serves;
  ASSERT_EQ(balls.size(), 4U);
  int reported = 0;
  const auto ranked = searchReadyPostures(sim, balls, rs, [&](int done, int total) {
    reported = done;
    EXPECT_LE(done, total);
  });
  ASSERT_FALSE(ranked.empty());
  EXPECT_EQ(reported, static_cast<int>(ranked.size()));
  EXPECT_LE(ranked.size(), 4U);  // at most one per IK branch of the one reachable position
  const kinematics::ArmModel& arm = sim.arm();
  kinematics::KinematicsData fk;
  for (std::size_t k = 0; k < ranked.size(); ++k) {
    const ReadyCandidate& c = ranked[k];
    EXPECT_LT((c.racket - rs.racket_positions[0]).norm(), 1e-12);
    EXPECT_TRUE(arm.withinLimits(c.joints, 1e-9));
    kinematics::forwardKinematics(arm, c.joints, fk);
    EXPECT_LT((fk.racket.translation() - c.racket).norm(), 1e-9);
    EXPECT_FALSE(
        kinematics::checkCollision(arm, fk, sim.pipelineConfig().collision_margin_m).collides);
    EXPECT_GE(c.feasible, 0);
    EXPECT_LE(c.feasible, 4);
    if (k > 0) {
      EXPECT_GE(ranked[k - 1].feasible, c.feasible);
    }
  }
  // The shipped home posture is this search's choice there (4 decimals in pipeline.yaml).
  const auto& home = sim.pipelineConfig().ready_postures[0];
  const bool found = std::any_of(ranked.begin(), ranked.end(), [&](const ReadyCandidate& c) {
    return (c.joints - home).cwiseAbs().maxCoeff() < 1e-4;
  });
  EXPECT_TRUE(found) << formatReadySearch(ranked, 4, 4);
  EXPECT_NE(formatReadySearch(ranked, 4, 4).find("ready posture candidates: "), std::string::npos);
}

}  // namespace
}  // namespace tt::rally
