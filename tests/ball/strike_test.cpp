// Return planning: planned racket states, re-simulated through the same
// rebound and flight models, land on their targets and clear the net; the
// patterns differ in speed and spin; mirrored problems give mirrored plans.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>

#include "tt/ball/config.hpp"
#include "tt/ball/serve.hpp"
#include "tt/core/config.hpp"
#include "tt/geometry/euler_zyz.hpp"
#include "tt/strike/return_planner.hpp"

namespace tb = tt::ball;
namespace ts = tt::strike;
using tb::Vec3;

namespace {

struct Fixture {
  tb::BallConfig ball = tb::loadBallConfig(std::string(TT_CONFIG_DIR) + "/ball.yaml");
  ts::StrokeSettings strokes = ts::loadStrokeSettings(std::string(TT_CONFIG_DIR) + "/strokes.yaml");
};

// Incoming balls at the stroke plane from generated serves (true physics).
std::vector<tb::BallState> incomingBalls(const tb::BallConfig& c, int count) {
  std::vector<tb::BallState> out;
  for (std::uint64_t seed = 100; out.size() < static_cast<std::size_t>(count); ++seed) {
    tb::BallState s = tb::generateServe(c.model, c.serve, seed);
    tb::FlyOptions opt;
    opt.plane_x = c.serve.stroke_plane_x;
    while (tb::flyToNextEvent(c.model, s, opt) == tb::FlightEvent::kTableBounce) {
    }
    out.push_back(s);
  }
  return out;
}

// Topspin component of the outgoing spin: about z x (horizontal heading).
double topspin(const ts::StrikePlan& p) {
  Vec3 heading = p.outgoing_velocity;
  heading.z() = 0.0;
  return p.outgoing_spin.dot(Vec3::UnitZ().cross(heading.normalized()));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST(ReturnPlanner, PlansLandOnTheTargetAndClearTheNetOverAGrid) {
  const Fixture f;
  const ts::ReturnPlanner planner(f.ball.model, f.ball.racket, f.strokes);
  int ok = 0;
  int total = 0;
  for (const auto& in : incomingBalls(f.ball, 8)) {
    for (double tx : {-1.15, -0.8, -0.4}) {
      for (double ty : {-0.55, 0.0, 0.55}) {
        for (ts::StrokePattern pattern : ts::kAllPatterns) {
          ++total;
          const ts::StrikePlan plan = planner.plan({in, {tx, ty}, pattern});
          if (plan.status != ts::PlanStatus::kOk) {
            EXPECT_EQ(plan.status, ts::PlanStatus::kNetUnclearable) << ts::toString(plan.status);
            continue;
          }
          ++ok;
          tb::BallState landed;
          double clearance = 0.0;
          const auto ev =
              ts::simulateReturn(f.ball.model, f.ball.racket, in, plan, landed, clearance);
          ASSERT_EQ(ev, tb::FlightEvent::kTableBounce) << ts::toString(pattern);
          EXPECT_LT(std::hypot(landed.position.x() - tx, landed.position.y() - ty), 0.01)
              << ts::toString(pattern) << " target " << tx << "," << ty;
          EXPECT_GE(clearance, f.strokes.net_margin_m - 1e-3) << ts::toString(pattern);
          EXPECT_NEAR(landed.t - in.t, plan.flight_time_s, 1e-3);
        }
      }
    }
  }
  EXPECT_GE(ok, total * 9 / 10) << ok << " of " << total;
}

TEST(ReturnPlanner, EachPatternHasItsOwnSpeedAndSpinRange) {
  const Fixture f;
  const ts::ReturnPlanner planner(f.ball.model, f.ball.racket, f.strokes);
  std::map<ts::StrokePattern, std::vector<double>> speed;
  std::map<ts::StrokePattern, std::vector<double>> spin;
  for (const auto& in : incomingBalls(f.ball, 6)) {
    for (double tx : {-1.0, -0.6}) {
      for (double ty : {-0.4, 0.4}) {
        // Keep only cases every pattern can play, so the vectors stay aligned.
        std::map<ts::StrokePattern, ts::StrikePlan> plans;
        for (ts::StrokePattern pattern : ts::kAllPatterns) {
          plans[pattern] = planner.plan({in, {tx, ty}, pattern});
        }
        if (std::all_of(plans.begin(), plans.end(),
                        [](const auto& kv) { return kv.second.status == ts::PlanStatus::kOk; })) {
          for (const auto& [pattern, plan] : plans) {
            speed[pattern].push_back(plan.outgoing_velocity.norm());
            spin[pattern].push_back(topspin(plan));
          }
        }
      }
    }
  }
  for (ts::StrokePattern p : ts::kAllPatterns) {
    ASSERT_GE(speed[p].size(), 10U) << ts::toString(p);
    const auto [lo, hi] = std::minmax_element(speed[p].begin(), speed[p].end());
    const auto [slo, shi] = std::minmax_element(spin[p].begin(), spin[p].end());
    std::printf("%-10s speed %.2f..%.2f m/s  topspin %.0f..%.0f rad/s\n",
                std::string(ts::toString(p)).c_str(), *lo, *hi, *slo, *shi);
  }
  using P = ts::StrokePattern;
  // Speed: smash > drive > loop > push-block > chop (medians).
  EXPECT_GT(median(speed[P::kSmash]), median(speed[P::kDrive]));
  EXPECT_GT(median(speed[P::kDrive]), median(speed[P::kLoop]));
  EXPECT_GT(median(speed[P::kLoop]), median(speed[P::kPushBlock]));
  EXPECT_GT(median(speed[P::kPushBlock]), median(speed[P::kChop]));
  // Spin: every chop backspins, every loop topspins more than any drive.
  EXPECT_LT(*std::max_element(spin[P::kChop].begin(), spin[P::kChop].end()), 0.0);
  EXPECT_GT(*std::min_element(spin[P::kLoop].begin(), spin[P::kLoop].end()),
            *std::max_element(spin[P::kDrive].begin(), spin[P::kDrive].end()));
  EXPECT_GT(median(spin[P::kDrive]), median(spin[P::kSmash]));
  // Case by case (same incoming ball, same target): smash >= drive > chop.
  for (std::size_t i = 0; i < speed[P::kSmash].size(); ++i) {
    // When the net limits both, they share the lowest clearing arc (the planner
    // finds it to ~3 ms of flight time): equal within 2 %.
    EXPECT_GT(speed[P::kSmash][i], 0.98 * speed[P::kDrive][i]) << "case " << i;
    EXPECT_GT(speed[P::kDrive][i], speed[P::kChop][i]) << "case " << i;
    EXPECT_GT(spin[P::kLoop][i], spin[P::kDrive][i]) << "case " << i;
    EXPECT_GT(spin[P::kDrive][i], spin[P::kChop][i]) << "case " << i;
  }
}

TEST(ReturnPlanner, MirroredProblemGivesMirroredPlan) {
  const Fixture f;
  const ts::ReturnPlanner planner(f.ball.model, f.ball.racket, f.strokes);
  tb::BallState in = incomingBalls(f.ball, 1).front();
  in.position.y() = 0.2;
  in.velocity.y() = 0.4;
  in.spin = Vec3(10.0, 60.0, -20.0);
  tb::BallState mirrored = in;
  mirrored.position.y() *= -1.0;
  mirrored.velocity.y() *= -1.0;
  mirrored.spin.x() *= -1.0;
  mirrored.spin.z() *= -1.0;
  for (ts::StrokePattern pattern : ts::kAllPatterns) {
    const auto a = planner.plan({in, {-0.8, 0.3}, pattern});
    const auto b = planner.plan({mirrored, {-0.8, -0.3}, pattern});
    ASSERT_EQ(a.status, ts::PlanStatus::kOk);
    ASSERT_EQ(b.status, ts::PlanStatus::kOk);
    const Eigen::Vector3d flip(1.0, -1.0, 1.0);
    EXPECT_LT((a.racket_position.cwiseProduct(flip) - b.racket_position).norm(), 1e-6);
    EXPECT_LT((a.racket_velocity.cwiseProduct(flip) - b.racket_velocity).norm(), 1e-5);
    EXPECT_LT((a.contact_normal.cwiseProduct(flip) - b.contact_normal).norm(), 1e-6);
    EXPECT_LT((a.outgoing_velocity.cwiseProduct(flip) - b.outgoing_velocity).norm(), 1e-5);
    EXPECT_NEAR(a.flight_time_s, b.flight_time_s, 1e-9);
  }
}

TEST(ReturnPlanner, RacketPoseIsConsistent) {
  const Fixture f;
  const ts::ReturnPlanner planner(f.ball.model, f.ball.racket, f.strokes);
  const tb::BallState in = incomingBalls(f.ball, 1).front();
  const auto p = planner.plan({in, {-0.9, 0.2}, ts::StrokePattern::kLoop});
  ASSERT_EQ(p.status, ts::PlanStatus::kOk);
  const Eigen::Matrix3d& r = p.racket_rotation;
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT((tt::geometry::rotationFromZyz(p.racket_euler_zyz) - r).norm(), 1e-9);
  EXPECT_LT((r.col(2) - p.contact_normal).norm(), 1e-12);
  EXPECT_LT(p.contact_normal.x(), 0.0);  // faces the opponent
  EXPECT_NEAR((in.position - p.racket_position).norm(), f.ball.model.table.ball_radius, 1e-12);
  EXPECT_DOUBLE_EQ(p.stroke_time, in.t);
  EXPECT_LT((r * f.strokes.params(ts::StrokePattern::kLoop).angular_velocity_racket -
             p.racket_angular_velocity)
                .norm(),
            1e-12);
}

TEST(ReturnPlanner, RejectsBadRequests) {
  const Fixture f;
  const ts::ReturnPlanner planner(f.ball.model, f.ball.racket, f.strokes);
  const tb::BallState in = incomingBalls(f.ball, 1).front();
  EXPECT_EQ(planner.plan({in, {0.5, 0.0}, ts::StrokePattern::kDrive}).status,
            ts::PlanStatus::kTargetOffTable);
  EXPECT_EQ(planner.plan({in, {-0.8, 0.9}, ts::StrokePattern::kDrive}).status,
            ts::PlanStatus::kTargetOffTable);
  tb::BallState bad = in;
  bad.velocity.x() = std::nan("");
  EXPECT_EQ(planner.plan({bad, {-0.8, 0.0}, ts::StrokePattern::kDrive}).status,
            ts::PlanStatus::kInvalidInput);
}

TEST(StrokeSettings, LoadsFivePatternsWithMeaning) {
  const Fixture f;
  for (ts::StrokePattern p : ts::kAllPatterns) {
    EXPECT_FALSE(f.strokes.params(p).meaning.empty());
    EXPECT_EQ(ts::patternFromString(ts::toString(p)), p);
  }
  EXPECT_FALSE(ts::patternFromString("lob").has_value());
  EXPECT_THROW((void)ts::loadStrokeSettings("/nonexistent/strokes.yaml"), tt::config::ConfigError);
}
