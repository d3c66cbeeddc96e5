// A simulated rally in one process and without real time: each serve of
// config/world.yaml's serve plan flies (true physics), 125 Hz observations of
// the true ball (Gaussian noise, the vision latency) go to the motion node's
// Pipeline, whose plans the ServoLoop streams over the SimBus to the emulated
// CiA 402 drives (tt_drive_sim); the measured joint positions are logged and
// scored with sim/world's contact model, like world_sim scores the main job.
// A fresh servo rig per serve: one serve's fault never spoils the next.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tt/kinematics/arm_model.hpp"
#include "tt/pipeline/pipeline.hpp"
#include "tt/world/racket_track.hpp"
#include "tt/world/rally_summary.hpp"
#include "tt/world/serve_plan.hpp"
#include "tt/world/world_config.hpp"

namespace tt::rally {

struct RallySettings {
  std::string config_dir;             ///< world.yaml, pipeline.yaml, ball.yaml, ... live here
  double observation_noise_m = 1e-3;  ///< per-axis 1-sigma of the observed ball position
  double camera_rate_hz = 125.0;      ///< observation rate
  double vision_latency_s = 0.010;    ///< capture -> observation delivered to the pipeline
  std::uint64_t noise_seed = 1;       ///< observation noise of serve i: from (seed, i)
  /// The balls fly with ball.yaml's model (the robot's own), not world.yaml's physics.
  bool same_physics = false;
};

/// Everything about one played serve.
struct ServeRun {
  world::PlannedServe serve;
  world::ServeOutcome outcome;
  std::vector<world::JointSample> joints;  ///< measured, world clock
  pipeline::PipelineCounters counters;     ///< of this serve
  pipeline::SkipReason skip = pipeline::SkipReason::none;
  kinematics::JointStrokeDiagnostics
      last_stroke;                         ///< of the latest stroke plan (why limits refused it)
  strike::StrikePlan last_strike;          ///< the latest return plan
  kinematics::PostureChoice last_posture;  ///< the search's latest posture (why it failed)
  strike::StrokePattern last_pattern = strike::StrokePattern::kPushBlock;
  bool servo_stopped = false;
  std::string stop_reason;  ///< the servo's stop report, if it stopped
  /// Racket position from the measured joints at the planned strike time,
  /// against the plan's racket position (m); NaN without a strike.
  double racket_to_plan_m = 0.0;
  /// The planned strike time against the true stroke-plane crossing (s).
  double strike_time_error_s = 0.0;
  /// Pipeline latency: observation in -> plan published, median (s).
  double plan_latency_median_s = 0.0;
  /// What the estimator had learned at the end (for the next serve).
  estimation::LearnedBallModel learned;
};

class RallySim {
 public:
  /// Loads every config (throws tt::config::ConfigError on bad files).
  explicit RallySim(const RallySettings& settings);

  [[nodiscard]] const world::WorldConfig& world() const noexcept { return world_; }
  [[nodiscard]] const kinematics::ArmModel& arm() const noexcept { return arm_; }
  [[nodiscard]] const pipeline::PipelineConfig& pipelineConfig() const noexcept {
    return pipeline_config_;
  }
  /// Overrides (for tuning or tests) before play().
  pipeline::PipelineConfig& pipelineConfig() noexcept { return pipeline_config_; }
  pipeline::PipelineModels& models() noexcept { return models_; }
  [[nodiscard]] const pipeline::PipelineModels& models() const noexcept { return models_; }

  /// Plays serve `index` of the world's launcher plan (world::planServe).
  ServeRun play(int index) const;
  /// Plays a planned serve (a real rally ball of world::planIncoming, or a
  /// launcher serve); its index seeds the observation noise.
  ServeRun play(const world::PlannedServe& serve) const;
  /// The same, the estimator continuing from what an earlier serve learned
  /// (its ServeRun::learned), as a motion node's estimator does over a day.
  ServeRun play(const world::PlannedServe& serve,
                const estimation::LearnedBallModel& learned) const;

 private:
  RallySettings settings_;
  world::WorldConfig world_;
  kinematics::ArmModel arm_;
  pipeline::PipelineConfig pipeline_config_;
  pipeline::PipelineModels models_;
};

/// The summary line of one serve (for progress output).
std::string describe(const ServeRun& run);

}  // namespace tt::rally
