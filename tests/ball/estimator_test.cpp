// The ball estimator on simulated noisy observations: stroke-point accuracy,
// outlier rejection, bounce segmentation and the prediction statuses.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "sim_observations.hpp"
#include "tt/ball/config.hpp"
#include "tt/ball/serve.hpp"
#include "tt/estimation/ball_estimator.hpp"
#include "tt/estimation/linearization.hpp"

namespace tb = tt::ball;
namespace te = tt::estimation;
using tb::Vec3;

namespace {

tb::BallConfig defaults() {
  return tb::loadBallConfig(std::string(TT_CONFIG_DIR) + "/ball.yaml");
}

// The shipped config with the paper's linear bounce law (ball.yaml ships the
// spin law): for the tests built on the linear law's k.
tb::BallConfig linearDefaults() {
  tb::BallConfig c = defaults();
  c.model.bounce.kind = tb::BounceKind::kLinear;
  return c;
}

// The true crossing of the stroke plane (after the robot-side bounce).
tb::BallState trueStroke(const tb::BallModel& m, const tb::BallState& initial, double plane_x) {
  tb::BallState s = initial;
  tb::FlyOptions opt;
  opt.plane_x = plane_x;
  opt.t_end = initial.t + 3.0;
  for (;;) {
    const auto ev = tb::flyToNextEvent(m, s, opt);
    if (ev == tb::FlightEvent::kPlane) {
      return s;
    }
    if (ev != tb::FlightEvent::kTableBounce) {
      ADD_FAILURE() << "serve does not reach the plane";
      return s;
    }
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

// The state 9-vector (position, velocity, spin) after flying to t through bounces.
te::Vec9 flownTo(const tb::BallModel& m, tb::BallState s, double t) {
  tb::FlyOptions opt;
  opt.t_end = t;
  opt.check_net = false;
  while (tb::flyToNextEvent(m, s, opt) == tb::FlightEvent::kTableBounce) {
  }
  te::Vec9 x;
  x << s.position, s.velocity, s.spin;
  return x;
}

TEST(BallLinearization, SaltationAndContactHeightMatchFiniteDifferences) {
  // Independent check of the bounce linearisation: perturb the state 2 ms
  // before the bounce (and, separately, the contact height), fly both
  // through it and compare the change 1 ms after the contact with the
  // flight transitions and the saltation matrix.
  tb::BallModel m = defaults().model;
  m.flight.magnus_km = 0.0015;
  m.bounce.linear.spin_gain = 0.74;
  tb::BallState start;
  start.position = Vec3(0.3, 0.1, 0.25);
  start.velocity = Vec3(3.4, 0.1, -2.0);
  start.spin = Vec3(5, 30, -8);
  tb::BallState before = start;
  tb::FlyOptions no_bounce;
  no_bounce.t_end = 1.0;
  no_bounce.apply_bounce = false;
  no_bounce.check_net = false;
  ASSERT_EQ(tb::flyToNextEvent(m, before, no_bounce), tb::FlightEvent::kTableBounce);
  const double t_contact = before.t;
  tb::BallState pre = start;
  no_bounce.t_end = t_contact - 2e-3;
  ASSERT_EQ(tb::flyToNextEvent(m, pre, no_bounce), tb::FlightEvent::kTimeLimit);
  tb::BallState after = before;
  m.bounce.apply(after, m.table.ball_radius);
  const te::Mat9 salt = te::bounceSaltation(m, before, after);
  const te::Mat9 into =
      te::flightTransition(m.flight, 0.5 * (pre.velocity + before.velocity), pre.spin, 2e-3);
  const te::Mat9 out = te::flightTransition(m.flight, after.velocity, after.spin, 1e-3);
  const double t_end = t_contact + 1e-3;
  const te::Vec9 nominal = flownTo(m, pre, t_end);
  for (int k = 0; k < te::kStateSize; ++k) {
    tb::BallState p = pre;
    const double step = k < 6 ? 1e-6 : 1e-3;
    if (k < 3) {
      p.position[k] += step;
    } else if (k < 6) {
      p.velocity[k - 3] += step;
    } else {
      p.spin[k - 6] += step;
    }
    const te::Vec9 moved = (flownTo(m, p, t_end) - nominal) / step;
    const te::Vec9 want = out * salt * into.col(k);
    EXPECT_LT((moved - want).norm(), 1e-3 * std::max(1.0, want.norm()))
        << "column " << k << "\nmoved " << moved.transpose() << "\nwant  " << want.transpose();
  }
  // A table (or turning point) higher by h is the ball lower by h.
  const double h = 1e-6;
  tb::BallState low = pre;
  low.position.z() -= h;
  te::Vec9 moved = flownTo(m, low, t_end);
  moved[2] += h;
  moved = (moved - nominal) / h;
  const te::Vec9 want = out * te::bounceHeightSensitivity(salt);
  EXPECT_LT((moved - want).norm(), 1e-3 * want.norm())
      << "moved " << moved.transpose() << "\nwant  " << want.transpose();
  EXPECT_GT(want[2], 0.0);  // a higher contact sends the ball up earlier
}

TEST(BallEstimator, StrokePointFromNoisyObservationsWithOutliersAndDrops) {
  const tb::BallConfig c = linearDefaults();
  // The serve carries spin; the estimator's model assumes none: the truth is
  // simulated with a spin-free copy so the test measures estimation, not
  // model mismatch (the real-data test covers that).
  std::vector<double> pos_err;
  std::vector<double> time_err;
  std::vector<double> normalised;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    tb::BallState serve = tb::generateServe(c.model, c.serve, seed);
    serve.spin.setZero();
    if (!tb::isValidServe(c.model, c.serve, serve)) {
      continue;
    }
    const tb::BallState truth = trueStroke(c.model, serve, c.estimator.stroke_plane_x);
    const auto traj = tb::sampleTrajectory(c.model, serve, 125.0, truth.t - 0.1);
    tt::testing::ObservationNoise noise;
    noise.drop_probability = 0.1;
    noise.outlier_probability = 0.05;
    const auto obs = tt::testing::observe(traj, noise, seed * 7919U);
    te::BallEstimator est(c.model, c.estimator);
    for (const auto& o : obs) {
      (void)est.update(o.obs);
    }
    const auto& p = est.prediction();
    ASSERT_EQ(p.status, te::PredictionStatus::kOk) << "seed " << seed;
    const double t_pred = tt::toSeconds(est.estimate().stampOf(p.at_plane.t));
    const double e = (p.at_plane.position - truth.position).norm();
    pos_err.push_back(e);
    time_err.push_back(std::abs(t_pred - truth.t));
    normalised.push_back(std::abs(p.at_plane.position.z() - truth.position.z()) / p.sigma_z);
    EXPECT_LT(e, 0.03) << "seed " << seed;
  }
  ASSERT_GE(pos_err.size(), 20U);
  // 5 mm noise, 100 ms before the stroke: a few mm at the stroke point.
  EXPECT_LT(median(pos_err), 0.008);
  EXPECT_LT(median(time_err), 0.002);
  // The reported uncertainty is honest: median |error| / sigma is near 0.67
  // for a calibrated Gaussian; accept a factor 2 either way.
  EXPECT_GT(median(normalised), 0.25);
  EXPECT_LT(median(normalised), 1.5);
}

TEST(BallEstimator, OneFalseDetectionDoesNotMoveThePrediction) {
  const tb::BallConfig c = defaults();
  tb::BallState serve = tb::generateServe(c.model, c.serve, 5);
  serve.spin.setZero();
  const auto traj = tb::sampleTrajectory(c.model, serve, 125.0, 0.5);
  const auto obs = tt::testing::observe(traj, {}, 11);
  te::BallEstimator clean(c.model, c.estimator);
  te::BallEstimator dirty(c.model, c.estimator);
  const std::size_t bad_at = obs.size() / 2;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    (void)clean.update(obs[i].obs);
    if (i == bad_at) {
      // A false detection 1 ms after a real one, 0.25 m off.
      te::Observation fake = obs[i].obs;
      fake.stamp += tt::fromMillis(1.0);
      fake.position += Vec3(0.1, -0.2, 0.1);
      EXPECT_EQ(dirty.update(fake), te::UpdateResult::kRejected);
    }
    (void)dirty.update(obs[i].obs);
    if (i > bad_at) {
      EXPECT_EQ(clean.prediction().status, dirty.prediction().status);
      EXPECT_LT(
          (clean.prediction().at_plane.position - dirty.prediction().at_plane.position).norm(),
          1e-9);
    }
  }
  EXPECT_EQ(dirty.estimate().rejected, clean.estimate().rejected + 1);
}

TEST(BallEstimator, SegmentsTheBounceAndFollowsTheBallAfterIt) {
  const tb::BallConfig c = defaults();
  tb::BallState serve = tb::generateServe(c.model, c.serve, 9);
  serve.spin.setZero();
  const tb::BallState truth = trueStroke(c.model, serve, c.estimator.stroke_plane_x);
  const auto traj = tb::sampleTrajectory(c.model, serve, 125.0, truth.t - 0.02);
  ASSERT_EQ(traj.bounces.size(), 1U);
  const auto obs = tt::testing::observe(traj, {}, 3);
  te::BallEstimator est(c.model, c.estimator);
  int accepted_after_bounce = 0;
  for (const auto& o : obs) {
    const auto r = est.update(o.obs);
    if (tt::toSeconds(o.obs.stamp) > traj.bounces[0].t && r == te::UpdateResult::kAccepted) {
      ++accepted_after_bounce;
    }
  }
  EXPECT_EQ(est.estimate().robot_bounces, 1);
  EXPECT_EQ(est.estimate().restarts, 0U);
  EXPECT_GT(accepted_after_bounce, 3);
  EXPECT_EQ(est.prediction().status, te::PredictionStatus::kOk);
  EXPECT_LT((est.prediction().at_plane.position - truth.position).norm(), 0.01);
}

TEST(BallEstimator, StatusesForNetOutAndAway) {
  const tb::BallConfig c = defaults();
  const te::Mat9 cov = te::Mat9::Identity() * 1e-6;
  te::PredictionRequest req;
  auto predict = [&](Vec3 p, Vec3 v) {
    tb::BallState s;
    s.position = p;
    s.velocity = v;
    return te::predictStroke(c.model, s, cov, req).status;
  };
  EXPECT_EQ(predict(Vec3(-0.4, 0, 0.1), Vec3(5, 0, 0)), te::PredictionStatus::kNet);
  EXPECT_EQ(predict(Vec3(-1.0, 0, 0.5), Vec3(12, 0, 0)), te::PredictionStatus::kOut);   // long
  EXPECT_EQ(predict(Vec3(-1.0, 0, 0.3), Vec3(4, 4, 0.5)), te::PredictionStatus::kOut);  // wide
  EXPECT_EQ(predict(Vec3(0.5, 0, 0.3), Vec3(-4, 0, 0)), te::PredictionStatus::kNeverReaches);
  EXPECT_EQ(predict(Vec3(1.3, 0, 0.3), Vec3(4, 0, 0)), te::PredictionStatus::kPassed);
  EXPECT_EQ(predict(Vec3(-1.2, 0, 0.3), Vec3(5.5, 0, 1.0)), te::PredictionStatus::kOk);
  EXPECT_EQ(predict(Vec3(0.1, 0, 0.3), Vec3(1.2, 0, 0.5)), te::PredictionStatus::kDoubleBounce);
}

TEST(BallEstimator, RestartsWhenTheBallIsLostOrReplaced) {
  const tb::BallConfig c = defaults();
  te::BallEstimator est(c.model, c.estimator);
  tb::BallState a = tb::generateServe(c.model, c.serve, 21);
  a.spin.setZero();
  const auto obs = tt::testing::observe(tb::sampleTrajectory(c.model, a, 125.0, 0.2), {}, 1);
  for (const auto& o : obs) {
    (void)est.update(o.obs);
  }
  ASSERT_TRUE(est.estimate().valid);
  // A different ball appears without a gap: after max_consecutive_rejections
  // the track restarts on it.
  tb::BallState b = tb::generateServe(c.model, c.serve, 22);
  b.spin.setZero();
  b.t = 0.2 + 0.008;
  auto traj_b = tb::sampleTrajectory(c.model, b, 125.0, 0.2);
  const auto obs_b = tt::testing::observe(traj_b, {}, 2);
  bool restarted = false;
  for (const auto& o : obs_b) {
    restarted |= est.update(o.obs) == te::UpdateResult::kTrackRestarted;
  }
  EXPECT_TRUE(restarted);
  EXPECT_LT((est.estimate().state.position - traj_b.samples.back().state.position).norm(), 0.01);
  EXPECT_EQ(est.estimate().ball_id, 2U) << "another ball gets another id";
}

TEST(BallEstimator, RestartAtABounceTheModelGotWrongKeepsTheBounce) {
  // The true ball bounces earlier and far harder than the estimator's bounce
  // model says, so the observations after the bounce are rejected until the track
  // restarts on them. The restarted track is the same ball just after its
  // bounce: it must keep the bounce, or the prediction would wait for a
  // bounce that already happened and call the ball out.
  const tb::BallConfig c = defaults();
  tb::BallModel truth_model = c.model;
  truth_model.bounce.linear.k = Vec3(0.68, 0.72, -0.95);
  truth_model.table.ball_radius = 0.04;  // and 2 cm higher: earlier than the model expects
  tb::BallModel est_model = c.model;
  est_model.bounce.linear.k = Vec3(0.68, 0.72, -0.35);
  tb::BallState serve;
  for (std::uint64_t seed = 1; seed < 100; ++seed) {
    serve = tb::generateServe(c.model, c.serve, seed);
    serve.spin.setZero();
    if (tb::isValidServe(truth_model, c.serve, serve)) {
      break;
    }
  }
  ASSERT_TRUE(tb::isValidServe(truth_model, c.serve, serve));
  const tb::BallState truth = trueStroke(truth_model, serve, c.estimator.stroke_plane_x);
  const auto traj = tb::sampleTrajectory(truth_model, serve, 125.0, truth.t - 0.06);
  ASSERT_EQ(traj.bounces.size(), 1U);
  ASSERT_GT(traj.bounces[0].position.x(), 0.0);
  tt::testing::ObservationNoise noise;
  noise.sigma_m = 0.001;
  te::BallEstimator est(est_model, c.estimator);
  for (const auto& o : tt::testing::observe(traj, noise, 5)) {
    (void)est.update(o.obs);
  }
  ASSERT_GE(est.estimate().restarts, 1U) << "the bounce mismatch must force a restart";
  EXPECT_EQ(est.estimate().robot_bounces, 1);
  EXPECT_EQ(est.prediction().status, te::PredictionStatus::kOk);
  EXPECT_EQ(est.estimate().ball_id, 1U) << "the restarted track is the same ball";
}

TEST(BallEstimator, RestartAfterABounceTooWeakInTheModelKeepsTheBounce) {
  // The model's bounce happens on time but is far too weak: the old track
  // has counted it and rises slowly when the track restarts on the fast
  // rising ball. The bounce must be counted once.
  const tb::BallConfig c = linearDefaults();
  tb::BallModel truth_model = c.model;
  truth_model.bounce.linear.k = Vec3(0.68, 0.72, -0.95);
  tb::BallModel est_model = c.model;
  est_model.bounce.linear.k = Vec3(0.68, 0.72, -0.05);
  tb::BallState serve;
  for (std::uint64_t seed = 1; seed < 100; ++seed) {
    serve = tb::generateServe(c.model, c.serve, seed);
    serve.spin.setZero();
    if (tb::isValidServe(truth_model, c.serve, serve)) {
      break;
    }
  }
  ASSERT_TRUE(tb::isValidServe(truth_model, c.serve, serve));
  const tb::BallState truth = trueStroke(truth_model, serve, c.estimator.stroke_plane_x);
  const auto traj = tb::sampleTrajectory(truth_model, serve, 125.0, truth.t - 0.06);
  tt::testing::ObservationNoise noise;
  noise.sigma_m = 0.001;
  te::BallEstimator est(est_model, c.estimator);
  for (const auto& o : tt::testing::observe(traj, noise, 6)) {
    (void)est.update(o.obs);
  }
  ASSERT_GE(est.estimate().restarts, 1U) << "the bounce mismatch must force a restart";
  EXPECT_EQ(est.estimate().robot_bounces, 1);
  EXPECT_EQ(est.prediction().status, te::PredictionStatus::kOk);
}

TEST(BallEstimator, NonFiniteAndOutOfOrderObservationsAreIgnored) {
  const tb::BallConfig c = defaults();
  te::BallEstimator est(c.model, c.estimator);
  te::Observation o;
  o.position = Vec3(std::nan(""), 0, 0);
  EXPECT_EQ(est.update(o), te::UpdateResult::kRejected);
  o.position = Vec3(-1.2, 0, 0.3);
  o.stamp = tt::fromMillis(8);
  EXPECT_EQ(est.update(o), te::UpdateResult::kTrackStarting);
  o.stamp = tt::fromMillis(4);
  EXPECT_EQ(est.update(o), te::UpdateResult::kOutOfOrder);
  EXPECT_FALSE(est.estimate().valid);
}

// ---- predicted path -------------------------------------------------------

namespace {

// Random incoming balls: serves (with spin) flown a random part of the way,
// some past their robot-side bounce, with a random covariance of estimator
// size (mm, cm/s, tens of rad/s).
struct PathCase {
  tb::BallState state;
  te::Mat9 cov;
  int robot_bounces = 0;
};

std::vector<PathCase> pathCases(const tb::BallConfig& c, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<PathCase> out;
  for (int i = 0; i < n; ++i) {
    PathCase pc;
    tb::BallState s = tb::generateServe(c.model, c.serve, seed * 1000U + static_cast<unsigned>(i));
    // Perturb so some balls go long, wide, into the net or bounce twice.
    s.velocity += Vec3(gauss(rng), 0.5 * gauss(rng), 0.5 * gauss(rng));
    tb::FlyOptions opt;
    opt.t_end = s.t + 0.6 * frac(rng);
    for (;;) {
      const auto ev = tb::flyToNextEvent(c.model, s, opt);
      if (ev == tb::FlightEvent::kTableBounce) {
        pc.robot_bounces += s.position.x() > 0.0 ? 1 : 0;
        continue;
      }
      break;
    }
    pc.state = s;
    Eigen::Matrix<double, 9, 9> a;
    for (int r = 0; r < 9; ++r) {
      for (int k = 0; k < 9; ++k) {
        a(r, k) = gauss(rng);
      }
    }
    te::Vec9 scale;
    scale << 3e-3, 3e-3, 3e-3, 0.05, 0.05, 0.05, 20.0, 20.0, 20.0;
    a = scale.asDiagonal() * a / 3.0;
    pc.cov = a * a.transpose();
    out.push_back(pc);
  }
  return out;
}

te::PredictionRequest strokeRequest(double plane_x, int robot_bounces) {
  te::PredictionRequest req;
  req.plane_x = plane_x;
  req.robot_bounces_seen = robot_bounces;
  return req;
}

// Bit-for-bit equality of a path point and predictStroke to its plane.
void expectSame(const te::PathPoint& p, const te::StrokePrediction& q, const std::string& what) {
  EXPECT_EQ(p.state.t, q.at_plane.t) << what;
  EXPECT_EQ(p.state.position, q.at_plane.position) << what;
  EXPECT_EQ(p.state.velocity, q.at_plane.velocity) << what;
  EXPECT_EQ(p.state.spin, q.at_plane.spin) << what;
  EXPECT_EQ(p.sigma_y, q.sigma_y) << what;
  EXPECT_EQ(p.sigma_z, q.sigma_z) << what;
  EXPECT_EQ(p.sigma_t, q.sigma_t) << what;
  EXPECT_EQ(p.after_robot_bounce, q.status == te::PredictionStatus::kOk) << what;
}

}  // namespace

TEST(PredictedPath, OnePlaneIsPredictStroke) {
  const tb::BallConfig c = defaults();
  int with_point = 0;
  int ok = 0;
  for (const PathCase& pc : pathCases(c, 300, 17)) {
    for (double plane : {0.9, 1.25, 1.5}) {
      const auto q =
          te::predictStroke(c.model, pc.state, pc.cov, strokeRequest(plane, pc.robot_bounces));
      te::PathRequest req;
      req.x_first = plane;
      req.planes = 1;
      req.robot_bounces_seen = pc.robot_bounces;
      const auto p = te::predictPath(c.model, pc.state, pc.cov, req);
      const std::string what = "x0 " + std::to_string(pc.state.position.x()) + " plane " +
                               std::to_string(plane) + " " + std::string(te::toString(q.status));
      ASSERT_EQ(p.status, q.status) << what;
      EXPECT_EQ(p.bounce.t, q.bounce.t) << what;
      EXPECT_EQ(p.bounce.velocity, q.bounce.velocity) << what;
      ASSERT_LE(p.count, 1);
      if (p.count == 1) {
        ++with_point;
        expectSame(p.points[0], q, what);
      } else {
        EXPECT_EQ(q.sigma_y, 0.0) << what;
      }
      ok += q.status == te::PredictionStatus::kOk ? 1 : 0;
    }
  }
  // The cases cover playable, pre-bounce and failed predictions.
  EXPECT_GT(ok, 300);
  EXPECT_GT(with_point - ok, 10);
  EXPECT_LT(ok, 850);
}

TEST(PredictedPath, EveryPointIsPredictStrokeToItsPlaneAlone) {
  const tb::BallConfig c = defaults();
  te::PathRequest req;  // 6 planes 1.05..1.55 m
  int points = 0;
  int pre_bounce = 0;
  for (const PathCase& pc : pathCases(c, 300, 29)) {
    req.robot_bounces_seen = pc.robot_bounces;
    const auto path = te::predictPath(c.model, pc.state, pc.cov, req);
    bool any_ok = false;
    int k_point = 0;
    for (int k = 0; k < req.planes; ++k) {
      const double x = te::pathPlaneX(req, k);
      const auto q =
          te::predictStroke(c.model, pc.state, pc.cov, strokeRequest(x, pc.robot_bounces));
      const bool crossed = q.status == te::PredictionStatus::kOk ||
                           (q.status == te::PredictionStatus::kOut && q.sigma_t > 0.0);
      const std::string what = "x0 " + std::to_string(pc.state.position.x()) + " plane " +
                               std::to_string(x) + " " + std::string(te::toString(q.status));
      if (k_point < path.count && std::abs(path.points[k_point].state.position.x() - x) < 1e-9) {
        ASSERT_TRUE(crossed) << what;
        expectSame(path.points[k_point], q, what);
        ++points;
        pre_bounce += path.points[k_point].after_robot_bounce ? 0 : 1;
        ++k_point;
      } else {
        // Not on the path: behind the ball, or not reached before the
        // roll-out stopped (a second bounce, net, floor, horizon).
        EXPECT_FALSE(crossed && k_point < path.count) << what;
        EXPECT_NE(q.status, te::PredictionStatus::kOk) << what;
      }
      any_ok = any_ok || q.status == te::PredictionStatus::kOk;
    }
    EXPECT_EQ(k_point, path.count);
    EXPECT_EQ(path.status == te::PredictionStatus::kOk, any_ok);
  }
  EXPECT_GT(points, 600);
  EXPECT_GT(pre_bounce, 20);
}

TEST(PredictedPath, SigmasMatchAMonteCarloPropagation) {
  const tb::BallConfig c = defaults();
  // A realistic estimate: the estimator's state and covariance 0.25 s into a
  // spinning serve (before its robot-side bounce).
  const tb::BallState serve = tb::generateServe(c.model, c.serve, 5);
  const auto obs = tt::testing::observe(tb::sampleTrajectory(c.model, serve, 125.0, 0.25), {}, 21);
  te::BallEstimator est(c.model, c.estimator);
  for (const auto& o : obs) {
    (void)est.update(o.obs);
  }
  ASSERT_TRUE(est.estimate().valid);
  ASSERT_EQ(est.estimate().robot_bounces, 0);
  te::PathRequest req;
  const auto path = est.predictPath(req);
  ASSERT_EQ(path.status, te::PredictionStatus::kOk);
  ASSERT_EQ(path.count, req.planes);

  const tb::BallState& mean = est.estimate().state;
  const Eigen::LLT<te::Mat9> llt(est.estimate().covariance);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const te::Mat9 l = llt.matrixL();
  std::mt19937_64 rng(99);
  std::normal_distribution<double> gauss(0.0, 1.0);
  constexpr int kSamples = 2000;
  // Per plane: sums of y, z, t and their squares over the samples that play.
  std::vector<std::array<double, 6>> sums(static_cast<std::size_t>(path.count),
                                          std::array<double, 6>{});
  std::vector<int> n(static_cast<std::size_t>(path.count), 0);
  for (int i = 0; i < kSamples; ++i) {
    te::Vec9 w;
    for (int k = 0; k < 9; ++k) {
      w[k] = gauss(rng);
    }
    const te::Vec9 dx = l * w;
    tb::BallState s = mean;
    s.position += dx.head<3>();
    s.velocity += dx.segment<3>(3);
    s.spin += dx.tail<3>();
    int bounces = 0;
    for (int k = 0; k < path.count; ++k) {
      tb::FlyOptions opt;
      opt.plane_x = te::pathPlaneX(req, k);
      opt.t_end = mean.t + 2.0;
      opt.check_net = s.position.x() < 0.0;
      tb::FlightEvent ev{};
      while ((ev = tb::flyToNextEvent(c.model, s, opt)) == tb::FlightEvent::kTableBounce) {
        bounces += s.position.x() > 0.0 ? 1 : 0;
      }
      if (ev != tb::FlightEvent::kPlane) {
        break;
      }
      if (bounces != (path.points[k].after_robot_bounce ? 1 : 0)) {
        continue;  // this sample is on the other side of the bounce here
      }
      auto& a = sums[static_cast<std::size_t>(k)];
      const double v[3] = {s.position.y(), s.position.z(), s.t};
      for (int j = 0; j < 3; ++j) {
        a[j] += v[j];
        a[3 + j] += v[j] * v[j];
      }
      ++n[static_cast<std::size_t>(k)];
    }
  }
  for (int k = 0; k < path.count; ++k) {
    const auto& a = sums[static_cast<std::size_t>(k)];
    const double m = n[static_cast<std::size_t>(k)];
    ASSERT_GT(m, 0.95 * kSamples) << "plane " << k;
    auto sd = [&](int j) { return std::sqrt(std::max(0.0, a[3 + j] / m - a[j] * a[j] / m / m)); };
    const te::PathPoint& p = path.points[k];
    EXPECT_NEAR(sd(0) / p.sigma_y, 1.0, 0.1) << "plane " << k << " y";
    EXPECT_NEAR(sd(1) / p.sigma_z, 1.0, 0.1) << "plane " << k << " z";
    EXPECT_NEAR(sd(2) / p.sigma_t, 1.0, 0.1) << "plane " << k << " t";
  }
}

TEST(PredictedPath, Statuses) {
  const tb::BallConfig c = defaults();
  const te::Mat9 cov = te::Mat9::Identity() * 1e-6;
  te::PathRequest req;
  auto predict = [&](Vec3 p, Vec3 v, int seen = 0) {
    tb::BallState s;
    s.position = p;
    s.velocity = v;
    te::PathRequest r = req;
    r.robot_bounces_seen = seen;
    return te::predictPath(c.model, s, cov, r);
  };
  // Flying away, or beyond every plane.
  auto away = predict(Vec3(0.5, 0, 0.3), Vec3(-4, 0, 0));
  EXPECT_EQ(away.status, te::PredictionStatus::kNeverReaches);
  EXPECT_EQ(away.count, 0);
  EXPECT_EQ(predict(Vec3(1.6, 0, 0.3), Vec3(4, 0, 0), 1).status, te::PredictionStatus::kPassed);
  // Into the net; long (all planes crossed before any bounce: none playable).
  EXPECT_EQ(predict(Vec3(-0.4, 0, 0.1), Vec3(5, 0, 0)).status, te::PredictionStatus::kNet);
  const auto long_ball = predict(Vec3(-1.0, 0, 0.5), Vec3(12, 0, 0));
  EXPECT_EQ(long_ball.status, te::PredictionStatus::kOut);
  EXPECT_EQ(long_ball.count, 6);
  for (int k = 0; k < long_ball.count; ++k) {
    EXPECT_FALSE(long_ball.points[k].after_robot_bounce);
  }
  // Slow: bounces twice before the first plane.
  const auto dbl = predict(Vec3(0.1, 0, 0.3), Vec3(1.2, 0, 0.5));
  EXPECT_EQ(dbl.status, te::PredictionStatus::kDoubleBounce);
  EXPECT_EQ(dbl.count, 0);
  // Bounces at ~1.15 m: the first plane is crossed before the bounce (not
  // playable), the rest after; increasing x and time.
  const auto late = predict(Vec3(0.2, 0, 0.3), Vec3(4, 0, 0));
  ASSERT_EQ(late.status, te::PredictionStatus::kOk);
  ASSERT_EQ(late.count, 6);
  EXPECT_GT(late.bounce.position.x(), 1.05);
  EXPECT_LT(late.bounce.position.x(), 1.15);
  EXPECT_FALSE(late.points[0].after_robot_bounce);
  for (int k = 1; k < late.count; ++k) {
    EXPECT_TRUE(late.points[k].after_robot_bounce) << k;
    EXPECT_NEAR(late.points[k].state.position.x(), te::pathPlaneX(req, k), 1e-9);
    EXPECT_GT(late.points[k].state.t, late.points[k - 1].state.t);
    EXPECT_GT(late.points[k].sigma_y, 0.0);
  }
  // Already past the bounce and the first planes: only the planes ahead.
  const auto ahead = predict(Vec3(1.3, 0, 0.2), Vec3(4, 0, 0.5), 1);
  ASSERT_EQ(ahead.status, te::PredictionStatus::kOk);
  EXPECT_EQ(ahead.count, 3);
  EXPECT_NEAR(ahead.points[0].state.position.x(), 1.35, 1e-9);
  // A slow ball bouncing twice inside the window: points up to the second
  // bounce only, still playable.
  const auto short_path = predict(Vec3(0.6, 0, 0.12), Vec3(1.6, 0, 0.3));
  EXPECT_EQ(short_path.status, te::PredictionStatus::kOk);
  EXPECT_GT(short_path.count, 0);
  EXPECT_LT(short_path.count, 6);
  // No track.
  te::BallEstimator est(c.model, c.estimator);
  EXPECT_EQ(est.predictPath(req).status, te::PredictionStatus::kNoTrack);
}

// Online bounce estimation (estimator.online_bounce_rate): one estimator
// follows a day's balls whose table bounces harder than its model says.
namespace {

struct Learned {
  tb::TableBounceModel law;
  int bounces = 0;
};

Learned followBalls(const tb::BallModel& truth, const tb::BallModel& model, double rate,
                    int balls) {
  const tb::BallConfig c = defaults();
  tb::EstimatorSettings settings = c.estimator;
  settings.online_bounce_rate = rate;
  settings.measurement_sigma_m = 0.001;
  te::BallEstimator est(model, settings);
  for (int k = 0; k < balls; ++k) {
    const tb::BallState serve =
        tb::generateServe(truth, c.serve, static_cast<std::uint64_t>(100 + k));
    const auto traj = tb::sampleTrajectory(truth, serve, 125.0, 1.0);
    est.reset();
    for (const auto& o : tt::testing::observe(traj, {0.001}, static_cast<std::uint64_t>(k))) {
      (void)est.update(o.obs);
    }
  }
  return {est.model().bounce, est.bouncesLearned()};
}

}  // namespace

TEST(BallEstimatorOnlineBounce, LearnsAHarderTableAcrossBalls) {
  const tb::BallModel model = linearDefaults().model;
  tb::BallModel truth = model;
  truth.bounce.linear.k = Vec3(0.74, 0.72, -0.94);
  const Learned on = followBalls(truth, model, 0.2, 25);
  EXPECT_GE(on.bounces, 20);
  EXPECT_NEAR(on.law.linear.k.z(), -0.94, 0.01);
  EXPECT_NEAR(on.law.linear.k.x(), 0.74, 0.02);
  // Off: the configured law, bit for bit.
  const Learned off = followBalls(truth, model, 0.0, 5);
  EXPECT_EQ(off.bounces, 0);
  EXPECT_EQ(off.law.linear.k, model.bounce.linear.k);
  // The model exact: it stays where it is.
  const Learned exact = followBalls(model, model, 0.2, 15);
  // Measured 0.0064 off: the bounce seen through the observation noise.
  EXPECT_NEAR(exact.law.linear.k.z(), model.bounce.linear.k.z(), 0.01);
  EXPECT_NEAR(exact.law.linear.k.x(), model.bounce.linear.k.x(), 0.01);
}

TEST(BallEstimatorOnlineBounce, LearnsTheSpinLawsRestitutionWithinItsLimit) {
  tb::BallModel model = defaults().model;
  model.bounce.kind = tb::BounceKind::kSpin;
  tb::BallModel truth = model;
  truth.bounce.spin.restitution = 0.94;
  const Learned on = followBalls(truth, model, 0.2, 25);
  EXPECT_NEAR(on.law.spin.restitution, 0.94, 0.01);
  // A table far from the model: the law moves at most 0.15.
  truth.bounce.spin.restitution = 0.7;
  const Learned far = followBalls(truth, model, 0.5, 25);
  EXPECT_NEAR(far.law.spin.restitution, model.bounce.spin.restitution - 0.15, 1e-9);
}

// Online drag estimation (estimator.online_drag_rate): the balls of a day
// fly with less drag than the model's (the MPI fit's 0.1212 against 0.1414).
namespace {

te::LearnedBallModel followDrag(const tb::BallModel& truth, const tb::BallModel& model, double rate,
                                int balls) {
  const tb::BallConfig c = defaults();
  tb::EstimatorSettings settings = c.estimator;
  settings.online_bounce_rate = 0.0;
  settings.online_drag_rate = rate;
  settings.measurement_sigma_m = 0.001;
  te::BallEstimator est(model, settings);
  for (int k = 0; k < balls; ++k) {
    const tb::BallState serve =
        tb::generateServe(truth, c.serve, static_cast<std::uint64_t>(300 + k));
    const auto traj = tb::sampleTrajectory(truth, serve, 125.0, 1.0);
    est.reset();
    for (const auto& o : tt::testing::observe(traj, {0.001}, static_cast<std::uint64_t>(k))) {
      (void)est.update(o.obs);
    }
  }
  return est.learned();
}

}  // namespace

TEST(BallEstimatorOnlineDrag, LearnsTheDragOfTheDaysBallsWithinItsLimit) {
  const tb::BallModel model = defaults().model;
  tb::BallModel truth = model;
  truth.flight.drag_kd = 0.1212;
  const te::LearnedBallModel on = followDrag(truth, model, 0.2, 30);
  EXPECT_GE(on.drags_learned, 25);
  EXPECT_NEAR(on.drag_kd, 0.1212, 0.004);
  // Off: the configured drag, bit for bit.
  const te::LearnedBallModel off = followDrag(truth, model, 0.0, 5);
  EXPECT_EQ(off.drags_learned, 0);
  EXPECT_EQ(off.drag_kd, model.flight.drag_kd);
  // The model exact: it stays near where it is.
  const te::LearnedBallModel exact = followDrag(model, model, 0.2, 20);
  EXPECT_NEAR(exact.drag_kd, model.flight.drag_kd, 0.004);
  // Far off (half the drag): at most 30 % below the configured value.
  truth.flight.drag_kd = 0.5 * model.flight.drag_kd;
  const te::LearnedBallModel far = followDrag(truth, model, 0.5, 30);
  EXPECT_NEAR(far.drag_kd, 0.7 * model.flight.drag_kd, 1e-12);
}

TEST(BallEstimatorOnlineDrag, ATrackKeepsItsDragAndTheNextTrackTakesTheLearnedOne) {
  const tb::BallConfig c = defaults();
  tb::BallModel truth = c.model;
  truth.flight.drag_kd = 0.1212;
  tb::EstimatorSettings settings = c.estimator;
  settings.online_drag_rate = 0.5;
  settings.measurement_sigma_m = 0.001;
  te::BallEstimator est(c.model, settings);
  const auto fly = [&](std::uint64_t seed) {
    const tb::BallState serve = tb::generateServe(truth, c.serve, seed);
    return tt::testing::observe(tb::sampleTrajectory(truth, serve, 125.0, 1.0), {0.001}, seed);
  };
  for (const auto& o : fly(301)) (void)est.update(o.obs);
  ASSERT_EQ(est.dragsLearned(), 1);
  EXPECT_LT(est.learned().drag_kd, c.model.flight.drag_kd);       // learned toward 0.1212
  EXPECT_EQ(est.model().flight.drag_kd, c.model.flight.drag_kd);  // this track kept its own
  est.reset();
  const auto next = fly(302);
  (void)est.update(next[0].obs);
  (void)est.update(next[1].obs);  // the next track starts
  EXPECT_EQ(est.model().flight.drag_kd, est.learned().drag_kd);
}

TEST(BallEstimatorOnlineDrag, AdoptCarriesWhatWasLearnedWithinTheSameBounds) {
  const tb::BallConfig c = defaults();
  tb::EstimatorSettings settings = c.estimator;
  settings.online_bounce_rate = 0.1;
  settings.online_drag_rate = 0.1;
  te::LearnedBallModel learned;
  learned.bounce = c.model.bounce;
  learned.bounce.spin.restitution = c.model.bounce.spin.restitution + 0.05;
  learned.bounces_learned = 7;
  learned.drag_kd = 0.125;
  learned.drags_learned = 9;
  te::BallEstimator est(c.model, settings);
  est.adopt(learned);
  EXPECT_DOUBLE_EQ(est.model().flight.drag_kd, 0.125);
  EXPECT_DOUBLE_EQ(est.model().bounce.spin.restitution, learned.bounce.spin.restitution);
  EXPECT_EQ(est.learned().drags_learned, 9);
  EXPECT_EQ(est.bouncesLearned(), 7);
  // Out of bounds or not finite: clamped to the learning's own bounds, or kept.
  learned.drag_kd = 1.0;
  learned.bounce.spin.restitution = std::nan("");
  te::BallEstimator clamped(c.model, settings);
  clamped.adopt(learned);
  EXPECT_DOUBLE_EQ(clamped.model().flight.drag_kd, 1.3 * c.model.flight.drag_kd);
  EXPECT_DOUBLE_EQ(clamped.model().bounce.spin.restitution, c.model.bounce.spin.restitution);
  // Nothing learned, or online estimation off: the configured model stays.
  te::BallEstimator none(c.model, settings);
  none.adopt(te::LearnedBallModel{});
  EXPECT_EQ(none.model().flight.drag_kd, c.model.flight.drag_kd);
  tb::EstimatorSettings off = c.estimator;
  off.online_bounce_rate = 0.0;
  off.online_drag_rate = 0.0;
  te::BallEstimator offline(c.model, off);
  learned.drag_kd = 0.125;
  offline.adopt(learned);
  EXPECT_EQ(offline.model().flight.drag_kd, c.model.flight.drag_kd);
}
