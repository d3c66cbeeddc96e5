// The closed loop in one process (tt::rally::RallySim): serves of
// config/world.yaml, 1 mm observation noise and 10 ms vision latency, the
// pipeline, the servo loop on the SimBus with the emulated drives, scored by
// sim/world's contact model from the measured joints.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tt/rally/rally.hpp"

namespace tt::rally {
namespace {

RallySettings settings() {
  RallySettings s;
  s.config_dir = TT_CONFIG_DIR;
  s.noise_seed = 7;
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
    // Where the face met the ball, from its centre: the estimator's error
    // at the commit time plus the drives' tracking.
    EXPECT_LT(run.outcome.contact.hit->offset, 0.02);
    // The measured racket at the strike is near the planned one (servo lead
    // and the drives' following lag), and the plan's strike time near the truth.
    EXPECT_LT(run.racket_to_plan_m, 0.03);
    EXPECT_LT(std::abs(run.strike_time_error_s), 0.005);
    // After the return the arm is back at ready.
    const auto& last = run.joints.back().q;
    for (int j = 0; j < 7; ++j)
      EXPECT_NEAR(last[j], sim.arm().ready()[j], 0.01) << "joint " << j + 1;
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
  for (const auto& j : run.joints)
    for (int k = 0; k < 7; ++k) ASSERT_NEAR(j.q[k], sim.arm().ready()[k], 2e-3);
}

TEST(PipelineClosedLoop, FeasibilityMapMarksTheForehandRegionAndNotTheFarSide) {
  const RallySim sim(settings());
  const std::string map = feasibilityMap(sim, 4);
  // Row z = 0.35 m: the 6th row after the two header lines; its cells
  // follow "  0.35  ", column c at y = -0.2 + 0.05 c.
  const auto at = map.find("  0.35  ");
  ASSERT_NE(at, std::string::npos) << map;
  const std::string row = map.substr(at + 8, 23);
  EXPECT_EQ(row[15], '#') << map;  // y = 0.55 m, where the serves go
  EXPECT_NE(row[0], '#') << map;   // y = -0.20 m, left of the shoulder: a backhand
  EXPECT_EQ(map.find("feasible: 0 "), std::string::npos) << map;
}

}  // namespace
}  // namespace tt::rally
