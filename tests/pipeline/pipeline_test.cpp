// The pipeline without the servo: config errors, the state machine over a
// serve, re-planning until the commit time, and balls it cannot play.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "pipeline_fixture.hpp"
#include "tt/core/config.hpp"
#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/pipeline/stroke_builder.hpp"

namespace tt::pipeline {
namespace {

using testing::arm;
using testing::configPath;

constexpr Nanos kPeriod = 3 * kNanosPerMilli;
constexpr Nanos kLead = 3 * kPeriod;

/// The pipeline, its mailbox and the reference source driven like the servo
/// does: one sample per 3 ms cycle, observations delivered as their capture
/// time passes.
struct Harness {
  // The shipped pipeline.yaml chooses the pattern by the strategy of
  // strategy.yaml (issue 11): the models of `config` include it.
  explicit Harness(const PipelineConfig& config)
      : Harness(config, loadPipelineModels(TT_CONFIG_DIR, config)) {}
  Harness(const PipelineConfig& config, const PipelineModels& models)
      : mailbox(static_cast<std::size_t>(config.trajectory_capacity)),
        source(mailbox, clock, arm().ready(), kLead),
        pipeline(config, models, arm(), mailbox, source, clock) {
    source.begin({});
    begin = clock.now();
  }

  struct Trace {
    std::vector<State> states;   // distinct states in order
    std::vector<Nanos> plan_at;  // when each new plan was published, minus the strike
    std::vector<servo::JointVector> references;
    /// The estimator's 1-sigma (larger of y, z) of the latest plan's ball.
    double plan_sigma_m = 0.0;
  };

  /// Plays serve `s` starting 0.2 s from now; runs `extra_s` beyond the serve.
  Trace run(const testing::Serve& s, std::uint64_t seed, double extra_s = 1.5) {
    Trace trace;
    trace.states.push_back(pipeline.state());
    const auto obs = testing::observe(s, seed);
    const Nanos t0 = clock.now() + 200 * kNanosPerMilli - fromSeconds(s.initial.t);
    const Nanos end = t0 + fromSeconds(s.at_plane.t) + fromSeconds(extra_s);
    std::size_t next = 0;
    std::uint64_t plans = 0;
    while (clock.now() < end) {
      clock.advance(kPeriod);
      servo::JointVector q{};
      (void)source.sample(clock.now() - begin + kLead, q);
      trace.references.push_back(q);
      while (next < obs.size() && t0 + obs[next].obs.stamp <= clock.now()) {
        estimation::Observation o = obs[next++].obs;
        o.stamp += t0;
        pipeline.onObservation(o);
      }
      pipeline.poll(clock.now());
      if (pipeline.counters().plans != plans) {
        plans = pipeline.counters().plans;
        trace.plan_at.push_back(clock.now() - pipeline.plannedStrikeTime());
        trace.plan_sigma_m = playedSigma();
      }
      if (pipeline.state() != trace.states.back()) trace.states.push_back(pipeline.state());
    }
    return trace;
  }

  /// The sigma of the hitting candidate the latest plan strikes (the one
  /// whose ball is the plan's ball: face centre + one radius along the normal).
  double playedSigma() const {
    const strike::StrikePlan& plan = pipeline.lastStrike();
    const ball::Vec3 ball =
        plan.racket_position + testing::models().ball.model.table.ball_radius * plan.contact_normal;
    const StrikeCandidates& c = pipeline.debugCandidates();
    double best = 1e9;
    double sigma = 0.0;
    for (int k = 0; k < c.count; ++k) {
      const StrikeCandidate& item = c.items[static_cast<std::size_t>(k)];
      const double d = (item.ball.position - ball).norm();
      if (d < best) {
        best = d;
        sigma = item.sigma;
      }
    }
    return sigma;
  }

  ManualClock clock{100 * kNanosPerSecond};
  TrajectoryMailbox mailbox;
  PlanReferenceSource source;
  Pipeline pipeline;
  Nanos begin = 0;
};

PipelineConfig defaults() {
  return loadPipelineConfig(configPath("pipeline.yaml"));
}

TEST(PipelineConfig, LoadsTheShippedFileAndNamesBadValues) {
  const PipelineConfig c = defaults();
  EXPECT_GT(c.commit_time_s, 0.0);
  EXPECT_LT(c.target.x(), 0.0);
  const std::string path = std::string(TT_BINARY_DIR) + "/pipeline_bad.yaml";
  const auto expectError = [&](const std::string& yaml, const std::string& needle) {
    std::ofstream(path) << yaml;
    try {
      (void)loadPipelineConfig(path);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("pipeline_bad.yaml"), std::string::npos) << e.what();
    }
  };
  const std::string good =
      "pipeline:\n  commit_time_s: 0.12\n  approach_time_s: 0.6\n  min_stroke_time_s: 0.1\n"
      "  reach_fraction: 0.95\n  max_prediction_sigma_m: 0.05\n  trajectory_capacity: 1024\n";
  expectError(good + "  target: [0.8, 0.0]\n  pattern: drive\n", "target");
  expectError(good + "  target: [-0.8, 0.0]\n  pattern: lob\n", "pattern");
  expectError(good + "  target: [-0.8, 0.0]\n  pattern: drive\n  speed: 3\n", "speed");
  expectError(good + "  target: [-0.8, 0.0]\n  pattern: drive\n  backswing_time_s: 0.7\n",
              "backswing_time_s");
}

TEST(Pipeline, StrokeBeyondTheJointLimitsIsRefusedAndTheArmStaysAtReady) {
  // The same ball with only 0.15 s for the whole stroke from rest: the
  // accelerations it needs exceed the arm's limits.
  PipelineConfig c = defaults();
  c.approach_time_s = 0.15;
  c.backswing_time_s = 0.0;
  c.min_stroke_time_s = 0.1;
  c.ready_count = 0;  // wait at robot.yaml's ready: no start-up move to the shipped home
  Harness h(c);
  const auto serve = testing::makeForehandServe(testing::models().ball, 3);
  const auto trace = h.run(serve, 11);
  const std::vector<State> want{State::idle, State::tracking, State::idle};
  EXPECT_EQ(trace.states, want);
  EXPECT_EQ(h.pipeline.counters().tracked, 1U);
  EXPECT_EQ(h.pipeline.counters().limits, 1U);
  EXPECT_EQ(h.pipeline.counters().plans, 0U);
  // The posture search (stroke_posture.hpp) refuses every option for the
  // limits before a joint stroke is planned (issue 11's stages): the stroke
  // planner is never asked, and the search says why.
  EXPECT_EQ(h.pipeline.search().ballFailure(), OptionFailure::limits);
  EXPECT_EQ(h.pipeline.lastStrokeResult(), kinematics::Result::Ok);
  for (const auto& q : trace.references)
    for (int i = 0; i < 7; ++i) ASSERT_EQ(q[static_cast<std::size_t>(i)], arm().ready()[i]);
}

TEST(Pipeline, ARefusedBallSeenPastTheWindowKeepsTheSearchsReason) {
  // As above, but the cameras keep seeing the ball after the stroke plane,
  // as the main job's do: the track ends when the path has passed, and the
  // ball is still counted for the limits that refused it.
  PipelineConfig c = defaults();
  c.approach_time_s = 0.15;
  c.backswing_time_s = 0.0;
  c.min_stroke_time_s = 0.1;
  c.ready_count = 0;
  Harness h(c);
  testing::Serve serve = testing::makeForehandServe(testing::models().ball, 3);
  serve.truth = ball::sampleTrajectory(testing::models().ball.model, serve.initial, 125.0,
                                       serve.at_plane.t - serve.initial.t + 0.4);
  (void)h.run(serve, 11);
  EXPECT_EQ(h.pipeline.counters().tracked, 1U);
  EXPECT_EQ(h.pipeline.counters().limits, 1U);
  EXPECT_EQ(h.pipeline.counters().no_stroke_point, 0U);
  EXPECT_EQ(h.pipeline.counters().plans, 0U);
}

TEST(Pipeline, ServeGoesIdleTrackingStrikingRecoveringIdle) {
  Harness h(defaults());
  const auto serve = testing::makeForehandServe(testing::models().ball, 3);
  const auto trace = h.run(serve, 11);
  const std::vector<State> want{State::idle, State::tracking, State::striking, State::recovering,
                                State::idle};
  const auto& d = h.pipeline.lastStrokeDiagnostics();
  EXPECT_EQ(trace.states, want) << kinematics::toString(h.pipeline.lastStrokeResult()) << ": peak "
                                << d.peak_velocity_ratio << " / " << d.peak_acceleration_ratio;
  // Re-plans start from the executed plan's state: the reference the servo
  // gets never jumps, one 3 ms step stays within the velocity limits (5 %
  // for the linear interpolation between samples of different plans).
  const auto& lim = arm().limits();
  for (std::size_t k = 1; k < trace.references.size(); ++k)
    for (int i = 0; i < 7; ++i)
      ASSERT_LE(std::abs(trace.references[k][static_cast<std::size_t>(i)] -
                         trace.references[k - 1][static_cast<std::size_t>(i)]),
                1.05 * lim.max_velocity(i) * 0.003)
          << "joint " << i + 1 << " at reference " << k;
  EXPECT_EQ(h.pipeline.counters().tracked, 1U);
  EXPECT_EQ(h.pipeline.counters().reachable, 1U);
  EXPECT_EQ(h.pipeline.counters().struck, 1U);
  // After the return the servo is sent the ready posture nearest the stroke's
  // contact posture (config/pipeline.yaml's forehand and backhand), at rest.
  const servo::JointVector& last = trace.references.back();
  const PipelineConfig shipped = defaults();
  const kinematics::JointVector& end =
      nearestReady(shipped, arm(), h.pipeline.lastStrokeDiagnostics().stroke_position);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(last[static_cast<std::size_t>(i)], end[i], 1e-6);
  const servo::JointVector& before = trace.references[trace.references.size() - 2];
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(last[static_cast<std::size_t>(i)], before[static_cast<std::size_t>(i)]);
}

TEST(Pipeline, PlannedTargetIsTheAimOfThePlayedOption) {
  // A fixed choice aims every ball at the configured target with the
  // configured pattern; the motion node logs both with each plan.
  PipelineConfig c = defaults();
  c.choice = PipelineConfig::Choice::fixed;
  c.target = Eigen::Vector2d(-0.7, 0.2);
  Harness h(c);
  EXPECT_TRUE(h.pipeline.plannedTarget().isZero());  // no plan yet
  const auto serve = testing::makeForehandServe(testing::models().ball, 3);
  (void)h.run(serve, 11);
  ASSERT_GT(h.pipeline.counters().plans, 0U);
  EXPECT_EQ(h.pipeline.plannedTarget(), c.target);
  EXPECT_EQ(h.pipeline.plannedPattern(), c.pattern);
  if (h.pipeline.counters().struck > 0) {
    EXPECT_EQ(h.pipeline.counters().pattern_strikes[static_cast<std::size_t>(c.pattern)], 1U);
  }
}

TEST(Pipeline, ReplansOnNewObservationsUntilTheCommitTime) {
  const PipelineConfig c = defaults();
  Harness h(c);
  const auto serve = testing::makeForehandServe(testing::models().ball, 5);
  const auto trace = h.run(serve, 13);
  // Several plans (one per accepted observation that kept the ball playable),
  // the last one published no later than the commit time before the strike.
  ASSERT_GE(trace.plan_at.size(), 5U);
  for (const Nanos at : trace.plan_at) EXPECT_LE(at, -fromSeconds(c.commit_time_s) + kPeriod);
  // The planned strike converges on the truth: the last plan's ball is where
  // the ball really crosses the plane of the played option. The shipped
  // pipeline.yaml strikes on any of the planes x_k of the window (issue 11),
  // not only on the stroke plane of serve.at_plane: the truth is rolled out
  // to each; the crossings are >= 0.1 m apart in x, so only the played one
  // can be within the bound.
  // The plan's ball is the face centre plus one ball radius along the face
  // normal (return_planner.cpp), not the face centre itself (20 mm off).
  const strike::StrikePlan& last = h.pipeline.lastStrike();
  const double radius = testing::models().ball.model.table.ball_radius;
  const ball::Vec3 planned_ball = last.racket_position + radius * last.contact_normal;
  const estimation::PathRequest window = pathRequest(c, 1.25, 2.0, 1);  // the planes of the config
  double nearest = 1e9;
  for (int k = 0; k < window.planes; ++k) {
    ball::BallState truth = serve.initial;
    ball::FlyOptions fly;
    fly.plane_x = estimation::pathPlaneX(window, k);
    fly.t_end = truth.t + 3.0;
    while (ball::flyToNextEvent(testing::models().ball.model, truth, fly) ==
           ball::FlightEvent::kTableBounce) {
    }
    if (std::abs(truth.position.x() - fly.plane_x) > 1e-9) continue;  // never reached the plane
    nearest = std::min(nearest, (planned_ball - truth.position).norm());
  }
  std::printf("[ figure ] last plan's ball against the truth: %.2f mm (its sigma %.2f mm)\n",
              1e3 * nearest, 1e3 * trace.plan_sigma_m);
  // Within the estimator's own uncertainty of that ball: 3 sigma per axis
  // (its sigma is honest, tests/ball/estimator_test.cpp), not a fixed 5 cm.
  ASSERT_GT(trace.plan_sigma_m, 0.0);
  EXPECT_LT(nearest, 3.0 * trace.plan_sigma_m);
}

TEST(Pipeline, UnreachableBallLeavesTheArmAtReadyAndSaysWhy) {
  PipelineConfig c = defaults();
  c.reach_fraction = 0.1;  // nothing on the stroke plane is inside 10 % of the reach
  c.ready_count = 0;       // wait at robot.yaml's ready: no start-up move to the shipped home
  Harness h(c);
  const auto serve = testing::makeForehandServe(testing::models().ball, 3);
  const auto trace = h.run(serve, 11);
  EXPECT_EQ(h.pipeline.counters().tracked, 1U);
  EXPECT_EQ(h.pipeline.counters().reachable, 0U);
  EXPECT_EQ(h.pipeline.counters().struck, 0U);
  EXPECT_EQ(h.pipeline.counters().not_reachable, 1U);
  EXPECT_EQ(h.pipeline.counters().plans, 0U);
  EXPECT_EQ(h.pipeline.state(), State::idle);
  for (const auto& q : trace.references)
    for (int i = 0; i < 7; ++i) ASSERT_EQ(q[static_cast<std::size_t>(i)], arm().ready()[i]);
}

TEST(Pipeline, ServoFaultStopsPlanningUntilCleared) {
  Harness h(defaults());
  h.pipeline.onServoFault();
  EXPECT_EQ(h.pipeline.state(), State::fault);
  const auto serve = testing::makeForehandServe(testing::models().ball, 3);
  (void)h.run(serve, 11);
  EXPECT_EQ(h.pipeline.counters().plans, 0U);
  EXPECT_EQ(h.pipeline.state(), State::fault);
  h.pipeline.clearFault();
  EXPECT_EQ(h.pipeline.state(), State::idle);
  (void)h.run(serve, 12);
  EXPECT_EQ(h.pipeline.counters().struck, 1U);
}

}  // namespace
}  // namespace tt::pipeline
