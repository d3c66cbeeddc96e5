// Shared set-up of the pipeline tests: the configs of config/, a serve from
// the configured range, and 125 Hz noisy observations of it (fixed seeds).
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "../ball/sim_observations.hpp"
#include "tt/ball/serve.hpp"
#include "tt/kinematics/arm_model.hpp"
#include "tt/pipeline/pipeline.hpp"
#include "tt/strike/stroke_patterns.hpp"
#include "tt/world/world_config.hpp"

namespace tt::pipeline::testing {

inline std::string configPath(const char* name) {
  return std::string(TT_CONFIG_DIR) + "/" + name;
}

inline PipelineModels models() {
  PipelineModels m;
  m.ball = ball::loadBallConfig(configPath("ball.yaml"));
  m.strokes = strike::loadStrokeSettings(configPath("strokes.yaml"));
  return m;
}

inline const kinematics::ArmModel& arm() {
  static const kinematics::ArmModel model =
      kinematics::ArmModel::loadFile(configPath("robot.yaml"));
  return model;
}

/// A valid serve of the configured range (seeded) and its true crossing of
/// the stroke plane after the robot-side bounce.
struct Serve {
  ball::BallState initial;
  ball::BallState at_plane;
  ball::SampledTrajectory truth;
};

inline Serve makeServe(const ball::BallConfig& c, std::uint64_t seed) {
  Serve s;
  for (;; ++seed) {
    s.initial = ball::generateServe(c.model, c.serve, seed);
    if (ball::isValidServe(c.model, c.serve, s.initial)) break;
  }
  ball::BallState b = s.initial;
  ball::FlyOptions opt;
  opt.plane_x = c.estimator.stroke_plane_x;
  opt.t_end = b.t + 3.0;
  while (ball::flyToNextEvent(c.model, b, opt) == ball::FlightEvent::kTableBounce) {
  }
  s.at_plane = b;
  s.truth = ball::sampleTrajectory(c.model, s.initial, 125.0, b.t - s.initial.t);
  return s;
}

/// The serve ranges of config/world.yaml (the simulated launcher).
inline const ball::ServeRange& worldServes() {
  static const ball::ServeRange range = world::loadWorldConfig(configPath("world.yaml")).serve;
  return range;
}

/// The first valid serve of world.yaml's launcher from `seed` on whose stroke
/// point lies in the middle of the arm's forehand stroke region (docs/pipeline.md).
inline Serve makeForehandServe(const ball::BallConfig& c, std::uint64_t seed) {
  ball::BallConfig world = c;
  world.serve = worldServes();
  for (;; ++seed) {
    Serve s = makeServe(world, seed);
    const auto& p = s.at_plane.position;
    if (p.y() > 0.52 && p.y() < 0.62 && p.z() > 0.3 && p.z() < 0.45) return s;
  }
}

/// Observations (stamps relative to the serve, t = 0 at stamp 0) up to the
/// stroke plane, 5 mm noise.
inline std::vector<tt::testing::SimObservation> observe(const Serve& s, std::uint64_t seed) {
  tt::testing::ObservationNoise noise;
  return tt::testing::observe(s.truth, noise, seed);
}

}  // namespace tt::pipeline::testing
