// The pipeline's named stages on their own: hitting candidates from
// hand-made predicted paths, the path request, the bounded stroke search
// (pattern order, kept option, per-observation bound, new ball), the stroke
// request builder and the nearest ready posture, the stroke collision check
// on hand-made trajectories; the new keys of pipeline.yaml; and the pipeline
// with two ready postures (the side picked early, the reposition continuous,
// the hold reference at the resting posture).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "pipeline_fixture.hpp"
#include "tt/core/config.hpp"
#include "tt/geometry/euler_zyz.hpp"
#include "tt/kinematics/collision.hpp"
#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/pipeline/strike_candidates.hpp"
#include "tt/pipeline/stroke_builder.hpp"
#include "tt/pipeline/stroke_collision.hpp"
#include "tt/pipeline/stroke_search.hpp"
#include "tt/strike/strategy.hpp"

namespace tt::pipeline {
namespace {

using kinematics::JointVector;
using testing::arm;
using testing::configPath;

// The session-5 backhand ready posture (racket at (1.30, -0.15, 0.25) m, in
// front of the body's left half): with robot.yaml's forehand ready, the
// two-posture set these tests exercise (the shipped file has one home posture).
const JointVector kBackhandReady =
    (JointVector() << -1.4772, 0.4554, 0.4903, 1.4221, -0.7472, -0.8342, -0.5975).finished();

estimation::PathPoint point(double x, double y, double z, double t, double sigma,
                            bool after_bounce = true) {
  estimation::PathPoint p;
  p.state.t = t;
  p.state.position = {x, y, z};
  p.state.velocity = {4.0, 0.3, 1.0};
  p.sigma_y = sigma;
  p.sigma_z = 0.5 * sigma;
  p.sigma_t = 0.001;
  p.after_robot_bounce = after_bounce;
  return p;
}

estimation::PredictedPath pathOf(const std::vector<estimation::PathPoint>& points) {
  estimation::PredictedPath path;
  path.status = estimation::PredictionStatus::kOk;
  for (const auto& p : points) path.points[static_cast<std::size_t>(path.count++)] = p;
  return path;
}

// ---------------------------------------------------------------- stage 1

TEST(StrikeCandidates, EachFilterCountsItsReasonAndTheRestAreOrderedBySigma) {
  PipelineConfig c;  // min height 0.05 m, reach 0.95, sigma 0.05 m
  // Shoulder at (1.5, 0.1, 0.63), reach 0.77 m: 0.95 of it is 0.73 m.
  constexpr double kNow = 1.0;
  constexpr double kMin = 0.12;
  const auto path = pathOf({
      point(1.05, 0.40, 0.30, 1.50, 0.010, false),  // before the robot-side bounce
      point(1.10, 0.40, 0.04, 1.52, 0.010),         // 4 cm above the table: too low
      point(1.15, -0.70, 0.30, 1.54, 0.010),        // 1.0 m from the shoulder: out of reach
      point(1.20, 0.40, 0.30, 1.56, 0.051),         // sigma 5.1 cm: too uncertain
      point(1.25, 0.40, 0.30, 1.10, 0.010),         // 0.1 s away: too soon
      point(1.30, 0.40, 0.30, 1.60, 0.030),         // playable, sigma 3 cm
      point(1.35, 0.40, 0.30, 1.62, 0.010),         // playable, 1 cm
      point(1.40, 0.40, 0.30, 1.64, 0.020),         // playable, 2 cm
      point(1.45, 0.40, 0.30, 1.66, 0.010),         // playable, 1 cm: after 1.35 (path order)
  });
  StrikeCandidates out;
  collectCandidates(c, arm(), path, kNow, kMin, out);
  EXPECT_EQ(out.before_bounce, 1);
  EXPECT_EQ(out.too_low, 1);
  EXPECT_EQ(out.out_of_reach, 1);
  EXPECT_EQ(out.too_uncertain, 1);
  EXPECT_EQ(out.too_soon, 1);
  ASSERT_EQ(out.count, 4);
  const std::vector<double> planes{1.35, 1.45, 1.40, 1.30};
  const std::vector<double> sigmas{0.010, 0.010, 0.020, 0.030};  // max(sigma_y, sigma_z)
  for (int k = 0; k < out.count; ++k) {
    const StrikeCandidate& s = out.items[static_cast<std::size_t>(k)];
    EXPECT_DOUBLE_EQ(s.plane_x, planes[static_cast<std::size_t>(k)]) << k;
    EXPECT_DOUBLE_EQ(s.ball.position.x(), s.plane_x);
    EXPECT_DOUBLE_EQ(s.sigma, sigmas[static_cast<std::size_t>(k)]) << k;
    EXPECT_DOUBLE_EQ(s.sigma_t, 0.001);
  }

  // Each reason alone: the same playable point with one property changed.
  const auto only = [&](const estimation::PathPoint& p) {
    StrikeCandidates o;
    collectCandidates(c, arm(), pathOf({p}), kNow, kMin, o);
    EXPECT_EQ(o.count, 0);
    return o;
  };
  EXPECT_EQ(only(point(1.3, 0.4, 0.3, 1.6, 0.01, false)).before_bounce, 1);
  EXPECT_EQ(only(point(1.3, 0.4, 0.049, 1.6, 0.01)).too_low, 1);
  EXPECT_EQ(only(point(1.3, 0.4, 0.3, 1.6, 0.0501)).too_uncertain, 1);
  EXPECT_EQ(only(point(1.3, 0.4, 0.3, kNow + kMin - 1e-3, 0.01)).too_soon, 1);
  // Just beyond 0.95 of the reach from the shoulder, in any direction.
  const Eigen::Vector3d far =
      arm().shoulderInWorld().translation() +
      (0.95 * arm().reach() + 1e-3) * Eigen::Vector3d(-1, -0.5, -0.3).normalized();
  EXPECT_EQ(only(point(far.x(), far.y(), far.z(), 1.6, 0.01)).out_of_reach, 1);
}

TEST(StrikeCandidates, PathRequestOfTheWindowAndOfTheFixedPlane) {
  PipelineConfig c;
  c.hitting = PipelineConfig::Hitting::window;
  c.hitting_x_first = 1.1;
  c.hitting_x_last = 1.5;
  c.hitting_planes = 5;
  const estimation::PathRequest w = pathRequest(c, 1.25, 1.5, 1);
  EXPECT_DOUBLE_EQ(w.x_first, 1.1);
  EXPECT_DOUBLE_EQ(w.x_last, 1.5);
  EXPECT_EQ(w.planes, 5);
  EXPECT_DOUBLE_EQ(w.horizon_s, 1.5);
  EXPECT_EQ(w.robot_bounces_seen, 1);
  c.hitting = PipelineConfig::Hitting::fixed_plane;
  const estimation::PathRequest f = pathRequest(c, 1.25, 2.0, 0);
  EXPECT_DOUBLE_EQ(f.x_first, 1.25);
  EXPECT_DOUBLE_EQ(f.x_last, 1.25);
  EXPECT_EQ(f.planes, 1);
  EXPECT_DOUBLE_EQ(f.horizon_s, 2.0);
  EXPECT_EQ(f.robot_bounces_seen, 0);
}

// ---------------------------------------------------------------- stages 2-4

/// The search's collaborators, from config/.
struct SearchSetup {
  PipelineModels models = testing::models();
  strike::ReturnPlanner planner{models.ball.model, models.ball.racket, models.strokes};
  strike::StrategyPolicy policy = strike::loadStrategy(configPath("strategy.yaml"));
  PipelineConfig config = loadPipelineConfig(configPath("pipeline.yaml"));
};

/// A candidate no option can play: the ball 1 m from the shoulder.
StrikeCandidate unplayable(double plane_x, double t = 1.6) {
  StrikeCandidate c;
  c.plane_x = plane_x;
  c.ball = point(plane_x, -0.75, 0.3, t, 0.01).state;
  c.sigma = 0.01;
  return c;
}

/// The true crossing of world.yaml's forehand serve: a playable candidate.
StrikeCandidate playable() {
  const auto serve = testing::makeForehandServe(testing::models().ball, 3);
  StrikeCandidate c;
  c.plane_x = serve.at_plane.position.x();
  c.ball = serve.at_plane;
  c.sigma = 0.005;
  return c;
}

StrikeCandidates candidatesOf(const std::vector<StrikeCandidate>& list) {
  StrikeCandidates out;
  for (const auto& c : list) out.items[static_cast<std::size_t>(out.count++)] = c;
  return out;
}

TEST(StrokeSearch, FixedChoiceTriesOnlyTheConfiguredPattern) {
  SearchSetup s;
  s.config.choice = PipelineConfig::Choice::fixed;
  s.config.pattern = strike::StrokePattern::kChop;
  s.config.target = {-0.6, 0.1};
  s.config.evaluations_per_observation = 1;
  StrokeSearch search(s.config, arm(), s.planner, nullptr);
  search.newBall(0);
  const auto cands = candidatesOf({unplayable(1.1), unplayable(1.2), unplayable(1.3)});
  for (int step = 0; step < 9; ++step) {
    EXPECT_EQ(search.step(cands, arm().ready(), 1.0, 1.0), nullptr);
    EXPECT_EQ(search.evaluationsLastStep(), 1);
    EXPECT_EQ(search.last().option.pattern, strike::StrokePattern::kChop) << step;
    EXPECT_EQ(search.last().option.target, s.config.target);
    // One pattern: the candidates in turn, sharpest (listed) first.
    EXPECT_DOUBLE_EQ(search.last().option.plane_x, 1.1 + 0.1 * (step % 3)) << step;
    EXPECT_FALSE(search.last().feasible);
  }
  EXPECT_NE(search.ballFailure(), OptionFailure::none);
  EXPECT_FALSE(search.hasKept());
}

TEST(StrokeSearch, StrategyChoiceTriesPatternsInTheStrategysOrder) {
  SearchSetup s;
  s.config.choice = PipelineConfig::Choice::strategy;
  s.config.evaluations_per_observation = 1;
  StrokeSearch search(s.config, arm(), s.planner, &s.policy);
  constexpr std::uint64_t kBall = 3;
  search.newBall(kBall);
  const auto cands = candidatesOf({unplayable(1.1), unplayable(1.2)});
  const strike::StrategyChoice want =
      strike::chooseStrokes(s.policy, strike::ballFeatures(cands.items[0].ball), kBall);
  ASSERT_EQ(want.count, 5);
  // Pattern-major: every candidate with the preferred pattern, then the next.
  for (int step = 0; step < 2 * want.count + 2; ++step) {
    EXPECT_EQ(search.step(cands, arm().ready(), 1.0, 1.0), nullptr);
    const int option = step % (2 * want.count);
    const auto rank = static_cast<std::size_t>(option / 2);
    EXPECT_EQ(search.last().option.pattern, want.order[rank]) << step;
    EXPECT_EQ(search.last().option.target, want.target[rank]) << step;
    EXPECT_DOUBLE_EQ(search.last().option.plane_x, option % 2 == 0 ? 1.1 : 1.2) << step;
  }
  EXPECT_EQ(search.strategy().order, want.order);
}

TEST(StrokeSearch, EvaluationsPerStepNeverExceedTheBound) {
  SearchSetup s;
  s.config.choice = PipelineConfig::Choice::strategy;
  for (const int bound : {1, 2, 3, 4, 7}) {
    s.config.evaluations_per_observation = bound;
    StrokeSearch search(s.config, arm(), s.planner, &s.policy);
    search.newBall(1);
    const auto cands = candidatesOf({unplayable(1.1), unplayable(1.2), unplayable(1.3)});
    int total = 0;
    for (int step = 0; step < 12; ++step) {
      EXPECT_EQ(search.step(cands, arm().ready(), 1.0, 1.0), nullptr);
      const int n = search.evaluationsLastStep();
      EXPECT_LE(n, bound);
      EXPECT_GE(n, 1);
      total += n;
      // The search goes on where it stopped; a step does less than the bound
      // only when it has reached the end of the 15 options (3 planes x 5
      // patterns), the next starts them again.
      if (n < bound) {
        EXPECT_EQ(total % 15, 0) << "bound " << bound << " step " << step;
      }
    }
  }
}

TEST(StrokeSearch, KeptOptionIsReEvaluatedFirstAndNewBallResets) {
  SearchSetup s;
  s.config.choice = PipelineConfig::Choice::strategy;
  s.config.evaluations_per_observation = 3;
  StrokeSearch search(s.config, arm(), s.planner, &s.policy);
  search.newBall(0);
  const StrikeCandidate good = playable();
  // The unplayable one first (it is the sharper): the search gets past it.
  const auto cands = candidatesOf({unplayable(1.1, good.ball.t), good});
  const double start_t = good.ball.t - 0.8;
  const StrokeEvaluation* kept = nullptr;
  for (int step = 0; step < 10 && kept == nullptr; ++step) {
    kept = search.step(cands, arm().ready(), start_t, 1.0);
  }
  ASSERT_NE(kept, nullptr) << "no pattern plays world.yaml's forehand serve";
  ASSERT_TRUE(search.hasKept());
  EXPECT_TRUE(kept->feasible);
  EXPECT_DOUBLE_EQ(kept->option.plane_x, good.plane_x);
  const StrokeOption option = kept->option;
  const kinematics::PostureChoice posture = kept->posture;

  // The next observation: the kept option first, alone, near its posture.
  const StrokeEvaluation* again = search.step(cands, arm().ready(), start_t + 0.008, 1.0);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(search.evaluationsLastStep(), 1);
  EXPECT_EQ(again->option.pattern, option.pattern);
  EXPECT_EQ(again->option.target, option.target);
  EXPECT_DOUBLE_EQ(again->option.plane_x, option.plane_x);
  EXPECT_EQ(again->posture.branch, posture.branch);
  EXPECT_EQ(again->posture.flipped, posture.flipped);
  EXPECT_LT(again->posture.candidates, posture.candidates);  // the hint's neighbourhood only

  // A new ball: nothing kept, no failure, the strategy's first option again.
  search.newBall(1);
  EXPECT_FALSE(search.hasKept());
  EXPECT_EQ(search.ballFailure(), OptionFailure::none);
  s.config.evaluations_per_observation = 1;  // read at every step
  EXPECT_EQ(search.step(cands, arm().ready(), start_t, 1.0), nullptr);
  const strike::StrategyChoice want =
      strike::chooseStrokes(s.policy, strike::ballFeatures(cands.items[0].ball), 1);
  EXPECT_EQ(search.last().option.pattern, want.order[0]);
  EXPECT_DOUBLE_EQ(search.last().option.plane_x, 1.1);
  EXPECT_EQ(search.strategy().order, want.order);
}

// ---------------------------------------------------------------- stage 5

TEST(StrokeBuilder, NearestReadyIsTheNearerInRangeNormalisedDistance) {
  PipelineConfig c;
  EXPECT_EQ(&nearestReady(c, arm(), arm().ready()), &arm().ready());  // none listed
  const JointVector q = arm().ready();
  // a is 0.5 rad away on joint 7 (range 4.0 rad: 0.125 of it), b 0.4 rad on
  // joint 4 (range 2.5: 0.16): b is nearer in radians, a in range.
  JointVector a = q;
  a(6) += 0.5;
  JointVector b = q;
  b(3) += 0.4;
  const JointVector range = arm().limits().upper - arm().limits().lower;
  ASSERT_LT((q - b).norm(), (q - a).norm());
  ASSERT_LT((q - a).cwiseQuotient(range).norm(), (q - b).cwiseQuotient(range).norm());
  c.ready_count = 2;
  c.ready_postures = {b, a};
  EXPECT_EQ(nearestReady(c, arm(), q), a);
  c.ready_postures = {a, b};
  EXPECT_EQ(nearestReady(c, arm(), q), a);
  // Nearer to b by range: b.
  JointVector near_b = b;
  near_b(6) += 0.1;
  EXPECT_EQ(nearestReady(c, arm(), near_b), b);
}

TEST(StrokeBuilder, RequestCarriesTheStrokeStateTheStartAndTheNearestReady) {
  SearchSetup s;
  s.config.choice = PipelineConfig::Choice::fixed;
  s.config.pattern = strike::StrokePattern::kPushBlock;
  StrokeSearch search(s.config, arm(), s.planner, nullptr);
  search.newBall(0);
  const StrikeCandidate good = playable();
  ASSERT_TRUE(search.evaluateOption(good, s.config.pattern, s.config.target, arm().ready(),
                                    good.ball.t - 0.8, 1.0))
      << static_cast<int>(search.last().failure);
  const StrokeEvaluation& e = search.last();
  s.config.ready_count = 2;  // a forehand and a backhand posture
  s.config.ready_postures = {arm().ready(), kBackhandReady};
  JointVector start = arm().ready();
  start(0) += 0.01;
  JointVector start_velocity = JointVector::Constant(0.2);
  for (const bool moving : {false, true}) {
    const kinematics::StrokeRequest r =
        buildStrokeRequest(s.config, arm(), e, 0.7, start, start_velocity, moving);
    EXPECT_DOUBLE_EQ(r.stroke_time, 0.7);
    EXPECT_EQ(r.position, e.strike.racket_position);
    EXPECT_LT((geometry::rotationFromZyz(r.euler_zyz) - e.posture.rotation).norm(), 1e-12);
    EXPECT_EQ(r.linear_velocity, e.strike.racket_velocity);
    EXPECT_EQ(r.angular_velocity, e.strike.racket_angular_velocity);
    EXPECT_DOUBLE_EQ(r.backswing_time, e.posture.backswing_time);
    EXPECT_TRUE(r.from_start_state);
    EXPECT_EQ(r.start_position, start);
    EXPECT_EQ(r.start_velocity, moving ? start_velocity : JointVector::Zero());
    EXPECT_TRUE(r.given_stroke_state);
    EXPECT_EQ(r.stroke_position, e.posture.position);
    EXPECT_EQ(r.stroke_velocity, e.posture.velocity);
    EXPECT_TRUE(r.given_end_posture);
    // The nearer of the two ready postures, computed here.
    const JointVector range = arm().limits().upper - arm().limits().lower;
    const double d0 = (e.posture.position - s.config.ready_postures[0]).cwiseQuotient(range).norm();
    const double d1 = (e.posture.position - s.config.ready_postures[1]).cwiseQuotient(range).norm();
    EXPECT_EQ(r.end_posture, s.config.ready_postures[d0 <= d1 ? 0 : 1]);
  }
}

// ---------------------------------------------------------------- stage 6

/// Lowest point of arm and racket above the table top, computed from the
/// frames alone (points over the table's footprint; +inf if none): the racket
/// rim densely (its lowest point is c_z - R sqrt(1 - n_z^2)), the capsules'
/// end points, each less its radius.
double heightOverTable(const kinematics::ArmModel& model, const kinematics::KinematicsData& fk) {
  const auto& g = model.collision();
  double lowest = std::numeric_limits<double>::infinity();
  const auto take = [&](const Eigen::Vector3d& p, double radius) {
    if (std::abs(p.x()) <= kinematics::kTableHalfLength &&
        std::abs(p.y()) <= kinematics::kTableHalfWidth) {
      lowest = std::min(lowest, p.z() - radius);
    }
  };
  const Eigen::Vector3d centre = fk.racket.translation();
  for (int k = 0; k < 3600; ++k) {
    const double a = 2.0 * M_PI * k / 3600.0;
    take(centre + g.racket_radius * (std::cos(a) * fk.racket.linear().col(0) +
                                     std::sin(a) * fk.racket.linear().col(1)),
         0.5 * g.racket_thickness);
  }
  const Eigen::Vector3d wrist = fk.frames[5].translation();
  take(wrist, g.hand_radius);
  take(wrist + g.hand_length * (centre - wrist).normalized(), g.hand_radius);
  take(fk.frames[3].translation(), g.forearm_radius);
  return lowest;
}

TEST(StrokeCollision, FirstSampleThatDipsTheRacketIntoTheTableIsReported) {
  const kinematics::ArmModel& model = arm();
  // A contact posture with the racket centre 3 cm above the table over its
  // end (the face's rim, 75 mm, then goes into it): the first of a few
  // face normals (toward the opponent, tilted up) that the arm can take there.
  kinematics::PostureRequest pr;
  pr.start = model.ready();
  kinematics::PostureSettings ps;
  ps.collision_margin = -1.0;
  kinematics::PostureWorkspace ws;
  kinematics::PostureChoice dip;
  bool found = false;
  for (const double y : {0.45, 0.3, 0.6}) {
    for (const double tilt : {0.0, 0.4, 0.8, -0.4}) {
      pr.position = {1.2, y, 0.03};
      pr.rotation = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                    kinematics::racketPose(model, model.ready()).linear();
      if (kinematics::choosePosture(model, ps, pr, ws, dip) != kinematics::Result::Unreachable) {
        found = true;
        break;
      }
    }
    if (found) break;
  }
  ASSERT_TRUE(found) << "no posture puts the racket there";
  // From ready (clear) to that posture, linearly in joint space, 3 ms apart.
  kinematics::JointTrajectory plan(200);
  plan.reset(0.5, 0.003);
  constexpr int kSamples = 120;
  for (int k = 0; k < kSamples; ++k) {
    const double s = static_cast<double>(k) / (kSamples - 1);
    ASSERT_TRUE(plan.push((1.0 - s) * model.ready() + s * dip.position, JointVector::Zero()));
  }
  constexpr double kMargin = 0.02;
  kinematics::KinematicsData fk;
  // The first sample whose lowest point is within the margin of the table top.
  int first = -1;
  for (int k = 0; k < kSamples && first < 0; ++k) {
    kinematics::forwardKinematics(model, plan.position(static_cast<std::size_t>(k)), fk);
    if (heightOverTable(model, fk) < kMargin) first = k;
  }
  ASSERT_GT(first, 0);
  const StrokeCollision c = checkStrokeCollision(model, plan, kMargin, fk);
  ASSERT_TRUE(c.collides);
  EXPECT_EQ(c.report.obstacle, kinematics::Obstacle::table);
  EXPECT_TRUE(c.report.collides);
  EXPECT_LT(c.report.clearance, kMargin);
  // The check's rim is a 24-gon less its sagitta (0.64 mm, conservative): it
  // may see the contact one sample early, never late.
  const int reported = static_cast<int>(std::lround((c.t - plan.start()) / plan.period()));
  EXPECT_NEAR(c.t, plan.time(static_cast<std::size_t>(reported)), 1e-12);
  EXPECT_GE(reported, first - 1);
  EXPECT_LE(reported, first);
  // Nothing before it collides.
  for (int k = 0; k < reported; ++k) {
    kinematics::forwardKinematics(model, plan.position(static_cast<std::size_t>(k)), fk);
    EXPECT_FALSE(kinematics::checkCollision(model, fk, kMargin).collides) << k;
  }
}

TEST(StrokeCollision, TrajectoryAtTheReadyPostureIsClear) {
  kinematics::JointTrajectory plan(200);
  plan.reset(0.0, 0.003);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(plan.push(arm().ready(), JointVector::Zero()));
  kinematics::KinematicsData fk;
  const StrokeCollision c = checkStrokeCollision(arm(), plan, 0.02, fk);
  EXPECT_FALSE(c.collides);
  kinematics::forwardKinematics(arm(), arm().ready(), fk);
  const kinematics::CollisionReport ready = kinematics::checkCollision(arm(), fk, 0.02);
  EXPECT_FALSE(ready.collides);
  EXPECT_DOUBLE_EQ(c.report.clearance, ready.clearance);  // the closest sample's report
  EXPECT_EQ(c.report.part, ready.part);
  EXPECT_EQ(c.report.obstacle, ready.obstacle);
}

// ---------------------------------------------------------------- config

TEST(PipelineConfig, EveryNewKeyIsRefusedWithFileKeyAndValue) {
  const PipelineConfig shipped = loadPipelineConfig(configPath("pipeline.yaml"));
  EXPECT_EQ(shipped.hitting, PipelineConfig::Hitting::window);
  EXPECT_EQ(shipped.choice, PipelineConfig::Choice::strategy);
  EXPECT_EQ(shipped.ready_count, 1);  // the home posture of tt_rally_sim --ready-search
  EXPECT_TRUE(arm().withinLimits(shipped.ready_postures[0]));
  EXPECT_NE(shipped.strategy_path.find("strategy.yaml"), std::string::npos);
  (void)strike::loadStrategy(shipped.strategy_path);  // resolved against config/

  const std::string path = std::string(TT_BINARY_DIR) + "/pipeline_stages_bad.yaml";
  const auto expectError = [&](const std::string& yaml, const std::string& key,
                               const std::string& value) {
    std::ofstream(path) << yaml;
    try {
      (void)loadPipelineConfig(path);
      ADD_FAILURE() << "no error for " << key << " = " << value;
    } catch (const config::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("pipeline_stages_bad.yaml"), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
      EXPECT_NE(what.find(value), std::string::npos) << what;
    }
  };
  const std::string base =
      "pipeline:\n  commit_time_s: 0.12\n  approach_time_s: 0.6\n  min_stroke_time_s: 0.1\n"
      "  reach_fraction: 0.95\n  max_prediction_sigma_m: 0.05\n  trajectory_capacity: 1024\n"
      "  target: [-0.8, 0.0]\n  pattern: drive\n";
  // Without the new keys: the fixed-plane, fixed-pattern pipeline.
  {
    std::ofstream(path) << base;
    const PipelineConfig c = loadPipelineConfig(path);
    EXPECT_EQ(c.hitting, PipelineConfig::Hitting::fixed_plane);
    EXPECT_EQ(c.choice, PipelineConfig::Choice::fixed);
    EXPECT_EQ(c.ready_count, 0);
  }
  const auto hitting = [](const std::string& mode, const std::string& first,
                          const std::string& last, const std::string& planes) {
    return "  hitting:\n    mode: " + mode + "\n    x_first: " + first + "\n    x_last: " + last +
           "\n    planes: " + planes + "\n    min_ball_height_m: 0.1\n";
  };
  expectError(base + hitting("sliding", "1.05", "1.5", "6"), "pipeline.hitting.mode", "sliding");
  expectError(base + hitting("window", "1.3", "1.2", "6"), "pipeline.hitting.x_last", "1.2");
  expectError(base + hitting("window", "1.05", "1.5", "0"), "pipeline.hitting.planes", "0");
  expectError(base + hitting("window", "1.05", "1.5", "six"), "pipeline.hitting.planes", "six");
  expectError(base + hitting("window", "0.2", "1.5", "6"), "pipeline.hitting.x_first", "0.2");
  const std::string posture = "      joints: [1.0, -0.2, 1.1, 1.3, 0.9, 1.1, 0.5]\n";
  expectError(base + "  ready_postures:\n    - name: a\n" + posture + "    - name: b\n" + posture +
                  "    - name: c\n" + posture,
              "pipeline.ready_postures", "name");
  expectError(
      base + "  ready_postures:\n    - name: a\n      joints: [1.0, -0.2, 1.1, 1.3, 0.9, 1.1]\n",
      "joints", "1.1");
  expectError(
      base +
          "  ready_postures:\n    - name: a\n      joints: [1.0, -0.2, .nan, 1.3, 0.9, 1.1, 0.5]\n",
      "joints", "nan");
  const std::string posture_keys =
      "  posture:\n    roll_samples: 12\n    psi_samples: 4\n    limit_use: 0.95\n"
      "    min_backswing_time_s: 0.2\n    limit_distance_weight: 0.2\n";
  expectError(base + posture_keys + "    max_backswing_time_s: 0.15\n",
              "pipeline.posture.max_backswing_time_s", "0.15");
  expectError(base + "  choice: strategy\n", "pipeline.strategy", "missing");
  expectError(base + "  choice: random\n", "pipeline.choice", "random");
  expectError(base + "  evaluations_per_observation: 0\n", "pipeline.evaluations_per_observation",
              "0");
  expectError(base + "  collision_margin_m: -0.01\n", "pipeline.collision_margin_m", "-0.01");
  expectError(base + "  side_choice_sigma_m: 2\n", "pipeline.side_choice_sigma_m", "2");
}

// ---------------------------------------------------------------- the pipeline

constexpr Nanos kPeriod = 3 * kNanosPerMilli;
constexpr Nanos kLead = 3 * kPeriod;

/// The shipped pipeline (two ready postures, the strategy) driven like the
/// servo does: one reference sample per 3 ms cycle.
struct TwoSidedHarness {
  /// `linear_bounce`: the robot's model with the paper's linear bounce law
  /// instead of ball.yaml's spin law.
  explicit TwoSidedHarness(const PipelineConfig& c, bool linear_bounce = false)
      : config(c),
        models(modelsFor(config, linear_bounce)),
        mailbox(static_cast<std::size_t>(config.trajectory_capacity)),
        source(mailbox, clock, arm().ready(), kLead),
        pipeline(config, models, arm(), mailbox, source, clock) {
    source.begin({});
    begin = clock.now();
  }

  static PipelineModels modelsFor(const PipelineConfig& c, bool linear_bounce) {
    PipelineModels m = loadPipelineModels(TT_CONFIG_DIR, c);
    if (linear_bounce) m.ball.model.bounce.kind = ball::BounceKind::kLinear;
    return m;
  }

  /// One cycle: the servo's sample, the due observations, poll.
  JointVector cycle(const std::vector<tt::testing::SimObservation>& obs, Nanos t0,
                    std::size_t& next) {
    clock.advance(kPeriod);
    servo::JointVector q{};
    (void)source.sample(clock.now() - begin + kLead, q);
    while (next < obs.size() && t0 + obs[next].obs.stamp <= clock.now()) {
      estimation::Observation o = obs[next++].obs;
      o.stamp += t0;
      pipeline.onObservation(o);
    }
    pipeline.poll(clock.now());
    JointVector out;
    for (int i = 0; i < kinematics::kJointCount; ++i) out(i) = q[static_cast<std::size_t>(i)];
    return out;
  }

  PipelineConfig config;
  PipelineModels models;
  ManualClock clock{100 * kNanosPerSecond};
  TrajectoryMailbox mailbox;
  PlanReferenceSource source;
  Pipeline pipeline;
  Nanos begin = 0;
};

/// A serve of world.yaml's launcher mirrored to the robot's backhand side.
testing::Serve backhandServe(std::uint64_t seed, bool linear_bounce = false) {
  ball::BallConfig c = testing::models().ball;
  if (linear_bounce) c.model.bounce.kind = ball::BounceKind::kLinear;
  c.serve = testing::worldServes();
  c.serve.y = {-0.08, -0.02};
  c.serve.azimuth = {-0.10, -0.08};
  for (;; ++seed) {
    testing::Serve s = testing::makeServe(c, seed);
    const auto& p = s.at_plane.position;
    if (p.y() > -0.35 && p.y() < -0.05 && p.z() > 0.15) return s;
  }
}

/// Plays `serve` through `h` to 1.5 s after the plane; the servo's references.
std::vector<JointVector> play(TwoSidedHarness& h, const testing::Serve& serve, std::uint64_t seed) {
  const auto obs = testing::observe(serve, seed);
  const Nanos t0 = h.clock.now() + 200 * kNanosPerMilli - fromSeconds(serve.initial.t);
  const Nanos end = t0 + fromSeconds(serve.at_plane.t) + fromSeconds(1.5);
  std::size_t next = 0;
  std::vector<JointVector> refs;
  while (h.clock.now() < end) refs.push_back(h.cycle(obs, t0, next));
  return refs;
}

/// No reference step beyond the velocity limit over one 3 ms servo cycle.
void expectContinuous(const std::vector<JointVector>& refs) {
  const auto& lim = arm().limits();
  for (std::size_t k = 1; k < refs.size(); ++k)
    for (int i = 0; i < kinematics::kJointCount; ++i)
      ASSERT_LE(std::abs(refs[k](i) - refs[k - 1](i)), lim.max_velocity(i) * 0.003)
          << "joint " << i + 1 << " at reference " << k;
}

/// The shipped config with a forehand and a backhand ready posture and the
/// early side choice on: the shipped file has one home posture and leaves the
/// choice off (0, measured on real balls); these tests are about that choice,
/// with the value it was designed with.
PipelineConfig sideChoiceConfig() {
  PipelineConfig config = loadPipelineConfig(configPath("pipeline.yaml"));
  config.ready_count = 2;
  config.ready_postures = {arm().ready(), kBackhandReady};
  config.side_choice_sigma_m = 0.15;
  config.max_prediction_sigma_m = 0.1;  // plans only once sharper than the side choice
  return config;
}

TEST(PipelineTwoReadyPostures, BackhandBallRepositionsToTheBackhandReadyPosture) {
  // No stroke can be planned (nothing inside 10 % of the reach): the move to
  // the backhand side is all that happens, and it runs to its end.
  PipelineConfig config = sideChoiceConfig();
  config.reach_fraction = 0.1;
  ASSERT_EQ(config.ready_count, 2);
  const JointVector& backhand = config.ready_postures[1];
  const auto serve = backhandServe(1);
  SCOPED_TRACE("ball at the plane " + std::to_string(serve.at_plane.position.y()) + ", " +
               std::to_string(serve.at_plane.position.z()));
  TwoSidedHarness h(config);
  const auto refs = play(h, serve, 17);
  EXPECT_EQ(h.pipeline.counters().repositions, 1U);
  EXPECT_EQ(h.pipeline.counters().plans, 0U);
  EXPECT_EQ(h.pipeline.counters().not_reachable, 1U);
  expectContinuous(refs);
  // It starts at robot.yaml's ready (the forehand), ends at the backhand one and rests there.
  EXPECT_LT((refs.front() - arm().ready()).cwiseAbs().maxCoeff(), 1e-12);
  int resting = 0;
  for (std::size_t k = refs.size(); k-- > 0;) {
    if ((refs[k] - backhand).cwiseAbs().maxCoeff() > 1e-12) break;
    ++resting;
  }
  EXPECT_GE(resting, 100) << "the reference does not rest at the backhand posture";
}

TEST(PipelineTwoReadyPostures, StrokeFromTheRepositionIsContinuous) {
  // The shipped postures and a playable backhand ball: the stroke is planned
  // while the arm still moves to the backhand side (the move takes ~1 s), from
  // the executed move's state.
  // Ball and robot with the linear bounce law (the test's serve was chosen
  // with it; ball.yaml's spin law predicts this ball sharply only after the
  // bounce, too late for a stroke from the moving start).
  const PipelineConfig config = sideChoiceConfig();
  const auto serve = backhandServe(1, true);
  SCOPED_TRACE("ball at the plane " + std::to_string(serve.at_plane.position.y()) + ", " +
               std::to_string(serve.at_plane.position.z()));
  TwoSidedHarness h(config, true);
  const auto refs = play(h, serve, 17);
  EXPECT_EQ(h.pipeline.counters().repositions, 1U);
  EXPECT_GE(h.pipeline.counters().plans, 1U);
  expectContinuous(refs);
}

TEST(PipelineTwoReadyPostures, HoldAfterARepositionHoldsTheRestingPosture) {
  // A second ready posture near the first (joint 1 turned 0.1 rad toward
  // world.yaml's forehand serve): the move takes 0.12 s and is over before
  // the stroke is planned (side picked at 0.5 m sigma, strokes below 6 cm).
  PipelineConfig config = sideChoiceConfig();
  config.side_choice_sigma_m = 0.5;
  config.max_prediction_sigma_m = 0.06;
  JointVector side = arm().ready();
  side(0) -= 0.1;
  const auto serve = testing::makeForehandServe(testing::models().ball, 3);
  const Eigen::Vector3d ball = serve.at_plane.position;
  if ((kinematics::racketPose(arm(), side).translation() - ball).norm() >
      (kinematics::racketPose(arm(), arm().ready()).translation() - ball).norm()) {
    side(0) += 0.2;  // the other way is nearer the ball
  }
  ASSERT_LT((kinematics::racketPose(arm(), side).translation() - ball).norm(),
            (kinematics::racketPose(arm(), arm().ready()).translation() - ball).norm());
  config.ready_postures[1] = side;
  TwoSidedHarness h(config);
  const auto obs = testing::observe(serve, 17);
  const Nanos t0 = h.clock.now() + 200 * kNanosPerMilli - fromSeconds(serve.initial.t);
  const Nanos end = t0 + fromSeconds(serve.at_plane.t) + fromSeconds(0.5);
  std::size_t next = 0;
  bool faulted = false;
  bool rested = false;
  std::vector<JointVector> refs;
  while (h.clock.now() < end) {
    const JointVector q = h.cycle(obs, t0, next);
    refs.push_back(q);
    if (faulted) {
      // The hold reference (plan id 0) is the posture the arm rests in.
      EXPECT_LT((q - side).cwiseAbs().maxCoeff(), 1e-12) << "the hold is not the resting posture";
      continue;
    }
    // The move is over and the arm rested at `side`; now a stroke plan is
    // with the servo: the fault replaces it by the hold.
    if (h.pipeline.counters().plans == 0) {
      rested = rested ||
               (h.pipeline.counters().repositions == 1 && (q - side).cwiseAbs().maxCoeff() < 1e-12);
    } else if (rested) {
      EXPECT_LT((q - side).cwiseAbs().maxCoeff(), 1e-3) << "the stroke starts where the arm rests";
      h.pipeline.onServoFault();
      faulted = true;
    }
  }
  EXPECT_EQ(h.pipeline.counters().repositions, 1U);
  ASSERT_TRUE(faulted) << "plans " << h.pipeline.counters().plans << " rested " << rested
                       << " skip " << toString(h.pipeline.lastSkip());
  EXPECT_EQ(h.pipeline.state(), State::fault);
  expectContinuous(refs);
}

}  // namespace
}  // namespace tt::pipeline
