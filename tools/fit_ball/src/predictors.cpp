#include "tt/ball_fit/evaluation.hpp"
#include "tt/ball_fit/fit.hpp"
#include "tt/estimation/ball_estimator.hpp"

namespace tt::ball_fit {

ball::EstimatorSettings realFlightSettings(ball::EstimatorSettings base) {
  base.accel_noise = 0.8;
  base.bounce_velocity_sigma = 0.15;
  base.bounce_height_sigma_m = 0.004;
  return base;
}

Predictor estimatorPredictor(const ball::BallModel& model, const ball::EstimatorSettings& settings,
                             const LabFrame& frame) {
  return [model, settings, frame](const EvalCase& c, std::size_t n_obs, Vec3& p_lab, double& t) {
    estimation::BallEstimator est(model, settings);
    const Flight& f = *c.flight;
    for (std::size_t i = 0; i < n_obs; ++i) {
      estimation::Observation o;
      o.stamp = fromSeconds(f.t[i]);
      o.position = frame.toWorld(f.p[i]);
      (void)est.update(o);
    }
    if (!est.estimate().valid) {
      return false;
    }
    const auto pred = est.predictToPlane(c.plane_x - frame.x_offset);
    if (pred.status != estimation::PredictionStatus::kOk) {
      return false;
    }
    p_lab = frame.toLab(pred.at_plane.position);
    t = toSeconds(est.estimate().stampOf(pred.at_plane.t));
    return true;
  };
}

ball::BallModel naiveModel() {
  ball::BallModel m;
  m.flight.gravity = 9.802;
  m.flight.drag_kd = 0.1414;
  m.flight.magnus_km = 0.0;
  m.bounce.kind = ball::BounceKind::kLinear;
  m.bounce.linear.k = Vec3(0.68, 0.72, -0.88);
  m.bounce.linear.b = Vec3::Zero();
  return m;
}

Predictor naivePredictor(const LabFrame& frame, std::size_t window) {
  const ball::BallModel model = naiveModel();
  return [model, frame, window](const EvalCase& c, std::size_t n_obs, Vec3& p_lab, double& t) {
    const Flight& f = *c.flight;
    const std::size_t first = n_obs > window ? n_obs - window : 0;
    ball::BallState s;
    if (!fitState(model, frame, f, first, n_obs, s)) {
      return false;
    }
    // Causal bounce detection: the lowest sample so far lies before the
    // window start and the ball has risen since.
    std::size_t low = 0;
    for (std::size_t i = 1; i < n_obs; ++i) {
      if (f.p[i].z() < f.p[low].z()) {
        low = i;
      }
    }
    const bool bounced = low + 2 < n_obs && f.p[n_obs - 1].z() > f.p[low].z() + 0.01;
    estimation::PredictionRequest req;
    req.plane_x = c.plane_x - frame.x_offset;
    req.robot_bounces_seen = bounced && low < first ? 1 : 0;
    const auto pred = estimation::predictStroke(model, s, estimation::Mat9::Identity() * 1e-6, req);
    if (pred.status != estimation::PredictionStatus::kOk) {
      return false;
    }
    p_lab = frame.toLab(pred.at_plane.position);
    t = pred.at_plane.t;
    return true;
  };
}

}  // namespace tt::ball_fit
