#include "tt/rally/rally.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

#include "tt/ball/config.hpp"
#include "tt/can/sim_bus.hpp"
#include "tt/core/random.hpp"
#include "tt/drive_sim/emulator.hpp"
#include "tt/drive_sim/emulator_config.hpp"
#include "tt/geometry/euler_zyz.hpp"
#include "tt/kinematics/collision.hpp"
#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/kinematics/joint_stroke.hpp"
#include "tt/servo/servo_config.hpp"
#include "tt/servo/servo_loop.hpp"
#include "tt/strike/return_planner.hpp"
#include "tt/strike/stroke_patterns.hpp"
#include "tt/world/scoring.hpp"

namespace tt::rally {
namespace {

// The servo loop's reference source is built after the loop (it reads the
// rig's clock); this forwards to it.
class ForwardingSource final : public servo::ReferenceSource {
 public:
  servo::ReferenceSource* inner = nullptr;
  void begin(const servo::JointVector& s) noexcept override { inner->begin(s); }
  bool sample(Nanos t, servo::JointVector& q) noexcept override { return inner->sample(t, q); }
};

// Servo loop and emulated drives on one SimBus stamped by a manual clock; the
// drives answer inside each send, so one cycle is deterministic.
class Rig {
 public:
  Rig(const servo::ServoConfig& config, const drive_sim::EmulatorConfig& emu,
      servo::ReferenceSource& source)
      : period_(config.period),
        bus_(can::SimBus::Options{8192, &clock_}),
        master_(bus_.connect("master")),
        drives_ep_(bus_.connect("drives")),
        emu_(emu, *drives_ep_),
        loop_(config, *master_, source) {
    drives_ep_->setHandler([this](const can::Frame& f) { emu_.handle(f, f.timestamp); });
    emu_.powerOn(clock_.now());
  }
  void cycle() {
    clock_.advance(period_);
    emu_.step(clock_.now());
    loop_.cycle(clock_.now());
  }
  ManualClock& clock() { return clock_; }
  servo::ServoLoop& loop() { return loop_; }

 private:
  Nanos period_;
  ManualClock clock_{kNanosPerSecond};
  can::SimBus bus_;
  std::unique_ptr<can::SimBusEndpoint> master_;
  std::unique_ptr<can::SimBusEndpoint> drives_ep_;
  drive_sim::DriveEmulator emu_;
  servo::ServoLoop loop_;
};

struct TimedObservation {
  Nanos deliver = 0;  // motion clock time the pipeline receives it
  estimation::Observation obs;
};

}  // namespace

RallySim::RallySim(const RallySettings& settings)
    : settings_(settings),
      world_(world::loadWorldConfig(settings.config_dir + "/world.yaml")),
      arm_(kinematics::ArmModel::loadFile(world_.robot_config_path)),
      pipeline_config_(pipeline::loadPipelineConfig(settings.config_dir + "/pipeline.yaml")) {
  if (settings.same_physics) world::useSamePhysics(world_);
  models_.ball = ball::loadBallConfig(world_.ball_config_path);
  models_.strokes = strike::loadStrokeSettings(settings.config_dir + "/strokes.yaml");
  models_.joint_stroke = pipeline_config_.joint_stroke;
  if (pipeline_config_.choice == pipeline::PipelineConfig::Choice::strategy) {
    models_.strategy = strike::loadStrategy(pipeline_config_.strategy_path);
  }
}

ServeRun RallySim::play(int index) const {
  return play(world::planServe(world_, index));
}

ServeRun RallySim::play(const world::PlannedServe& planned) const {
  return play(planned, estimation::LearnedBallModel{});
}

ServeRun RallySim::play(const world::PlannedServe& planned,
                        const estimation::LearnedBallModel& learned) const {
  ServeRun run;
  run.serve = planned;
  const int index = planned.index;
  const world::PlannedServe& serve = run.serve;
  const servo::ServoConfig servo_config =
      servo::loadServoConfig(settings_.config_dir + "/can.yaml");
  const drive_sim::EmulatorConfig emu_config =
      drive_sim::loadEmulatorConfig(settings_.config_dir + "/drive_emulator.yaml");

  ForwardingSource forward;
  Rig rig(servo_config, emu_config, forward);
  pipeline::TrajectoryMailbox mailbox(
      static_cast<std::size_t>(pipeline_config_.trajectory_capacity));
  pipeline::PlanReferenceSource source(mailbox, rig.clock(), arm_.ready(),
                                       servo_config.lead_cycles * servo_config.period);
  forward.inner = &source;
  pipeline::Pipeline pipe(pipeline_config_, models_, arm_, mailbox, source, rig.clock());
  pipe.adoptLearned(learned);
  if (!rig.loop().configure().ok) {
    run.servo_stopped = true;
    run.stop_reason = "servo configuration failed";
    return run;
  }
  for (int n = 0; n < 400 && rig.loop().state() == servo::ServoState::enabling; ++n) rig.cycle();
  // Let the arm reach its first ready posture (the pipeline moves it there
  // from robot.yaml's) and settle before the launch.
  for (int n = 0, settled = 0; n < 2000 && settled < 50; ++n) {
    rig.cycle();
    pipe.poll(rig.clock().now());
    settled = pipe.waitingAtReady() ? settled + 1 : 0;
  }

  // World time t_w maps to motion time offset + t_w (the launch is 0.1 s ahead).
  const Nanos offset = rig.clock().now() + 100 * kNanosPerMilli - fromSeconds(serve.launch.t);
  const auto motion = [&](double t_w) { return offset + fromSeconds(t_w); };
  const auto worldTime = [&](Nanos t_m) { return toSeconds(t_m - offset); };

  // The cameras see the incoming ball until it reaches the stroke plane (where
  // the racket takes it over).
  std::vector<TimedObservation> observations;
  {
    const double duration = serve.at_stroke_plane.t - serve.launch.t;
    const ball::SampledTrajectory truth =
        ball::sampleTrajectory(world::ballPhysics(world_.physics, serve.seed).model, serve.launch,
                               settings_.camera_rate_hz, duration);
    // The same noise on every platform for a seed.
    SplitMix64 noise(world::serveSeed(settings_.noise_seed, index));
    for (const auto& s : truth.samples) {
      TimedObservation o;
      o.obs.stamp = motion(s.state.t);
      o.obs.position =
          s.state.position + settings_.observation_noise_m *
                                 ball::Vec3(noise.gaussian(), noise.gaussian(), noise.gaussian());
      o.deliver = o.obs.stamp + fromSeconds(settings_.vision_latency_s);
      observations.push_back(o);
    }
  }

  const Nanos end = motion(serve.launch.t + world_.serve_interval_s) - servo_config.period;
  run.joints.reserve(static_cast<std::size_t>(world_.serve_interval_s / 0.003) + 16);
  std::size_t next = 0;
  Nanos planned_strike = 0;
  bool measured_strike = false;
  while (rig.clock().now() < end) {
    rig.cycle();
    const Nanos now = rig.clock().now();
    if (rig.loop().state() != servo::ServoState::running) {
      if (!run.servo_stopped) {
        run.servo_stopped = true;
        run.stop_reason = rig.loop().describeStop();
        pipe.onServoFault();
      }
    } else {
      world::JointSample j;
      j.t = worldTime(now);
      for (int i = 0; i < kinematics::kJointCount; ++i) {
        j.q[i] = rig.loop().drive(static_cast<std::size_t>(i)).actual_rad;
      }
      run.joints.push_back(j);
    }
    while (next < observations.size() && observations[next].deliver <= now) {
      pipe.onObservation(observations[next++].obs);
    }
    pipe.poll(now);
    if (pipe.state() == pipeline::State::striking || pipe.state() == pipeline::State::recovering) {
      planned_strike = pipe.plannedStrikeTime();
    }
    if (!measured_strike && planned_strike != 0 && now >= planned_strike && !run.joints.empty()) {
      measured_strike = true;
      const kinematics::Vector3 racket =
          kinematics::racketPose(arm_, run.joints.back().q).translation();
      run.racket_to_plan_m = (racket - pipe.lastStrike().racket_position).norm();
      if (std::getenv("TT_RALLY_DEBUG") != nullptr) {
        kinematics::JointVector qc;
        for (int i = 0; i < 7; ++i) qc[i] = rig.loop().commanded()[static_cast<std::size_t>(i)];
        kinematics::JointVector qp, qdp;
        const pipeline::PlannedStroke* ex = nullptr;
        (void)ex;
        std::fprintf(
            stderr, "strike: measured-plan %.1f mm, commanded-plan %.1f mm, q meas",
            run.racket_to_plan_m * 1e3,
            (kinematics::racketPose(arm_, qc).translation() - pipe.lastStrike().racket_position)
                    .norm() *
                1e3);
        for (int i = 0; i < 7; ++i) std::fprintf(stderr, " %.3f", run.joints.back().q[i]);
        std::fprintf(stderr, " cmd");
        for (int i = 0; i < 7; ++i) std::fprintf(stderr, " %.3f", qc[i]);
        std::fprintf(stderr, " plan qs");
        for (int i = 0; i < 7; ++i) {
          std::fprintf(stderr, " %.3f", pipe.lastStrokeDiagnostics().stroke_position[i]);
        }
        std::fprintf(stderr, "\n");
      }
      run.strike_time_error_s = worldTime(planned_strike) - serve.at_stroke_plane.t;
    }
  }
  if (!measured_strike) {
    run.racket_to_plan_m = std::numeric_limits<double>::quiet_NaN();
    run.strike_time_error_s = std::numeric_limits<double>::quiet_NaN();
  }
  run.counters = pipe.counters();
  run.skip = pipe.lastSkip();
  run.last_stroke = pipe.lastStrokeDiagnostics();
  run.last_posture = pipe.search().last().posture;
  run.last_pattern = pipe.search().last().option.pattern;
  run.last_strike = pipe.lastStrike();
  if (run.counters.not_reachable > 0) run.skip = pipeline::SkipReason::not_reachable;
  if (run.counters.plan_failed > 0) run.skip = pipeline::SkipReason::plan_failed;
  if (run.counters.ik_unreachable > 0) run.skip = pipeline::SkipReason::ik_unreachable;
  if (run.counters.collision > 0) run.skip = pipeline::SkipReason::collision;
  if (run.counters.limits > 0) run.skip = pipeline::SkipReason::limits;
  if (run.counters.no_stroke_point > 0) run.skip = pipeline::SkipReason::no_stroke_point;
  run.plan_latency_median_s = toSeconds(pipe.latency().plan.summary().p50);
  // Scored against what the played stroke aimed at, as the ball log gives it to world_sim.
  std::optional<world::AimedReturn> aim;
  if (run.counters.struck > 0) {
    const Eigen::Vector2d& target = pipe.plannedTarget();
    aim = world::AimedReturn{world::Vec3(target.x(), target.y(), 0.0),
                             std::string(strike::toString(pipe.plannedPattern()))};
  }
  run.outcome = world::scoreServe(world_, arm_, serve, run.joints, aim);
  run.learned = pipe.estimator().learned();
  return run;
}

std::string describe(const ServeRun& r) {
  const world::ServeOutcome& o = r.outcome;
  std::string what;
  if (r.servo_stopped) {
    what = "servo stopped: " + r.stop_reason;
  } else if (r.counters.struck == 0) {
    what = fmt::format("not played ({})", pipeline::toString(r.skip));
    if (r.skip == pipeline::SkipReason::limits || r.skip == pipeline::SkipReason::collision) {
      const auto& p = r.last_posture;
      if (p.limit == kinematics::PostureLimit::collision) {
        static constexpr const char* kPhase[] = {"contact", "backswing", "follow-through"};
        const int phase = std::clamp(p.collision_phase, 0, 2);
        what += fmt::format(
            ": {} (pattern {}: the {} within the margin of the {} at the {} posture, clearance "
            "{:.0f} mm)",
            kinematics::toString(p.limit), strike::toString(r.last_pattern),
            kinematics::armPartName(p.collision.part),
            kinematics::obstacleName(p.collision.obstacle), kPhase[phase],
            p.collision.clearance * 1e3);
      } else {
        what += fmt::format(": {} (pattern {}, {:.2f} of the limits, joint {})",
                            kinematics::toString(p.limit), strike::toString(r.last_pattern),
                            p.score, p.worst_joint + 1);
      }
    }
  } else if (!o.hit()) {
    what = fmt::format("missed (closest {:.1f} mm)", o.contact.closest_approach * 1e3);
  } else {
    what = fmt::format("hit ({}), intercept {:.1f} mm, {} landing error {:.0f} mm",
                       o.pattern.empty() ? "?" : o.pattern, o.contact.hit->offset * 1e3,
                       o.ret ? world::toString(o.ret->result) : "?",
                       o.ret ? o.ret->landing_error * 1e3 : 0.0);
  }
  if (o.collision) {
    what += fmt::format(" COLLISION {} with {} at t {:.3f} s ({:.1f} mm deep), ball lost",
                        o.collision->part, o.collision->obstacle, o.collision->t,
                        -o.collision->clearance * 1e3);
  }
  if (r.counters.struck > 0) {
    what += fmt::format(" [racket {:.1f} mm off the plan, strike time {:+.1f} ms]",
                        r.racket_to_plan_m * 1e3, r.strike_time_error_s * 1e3);
  }
  const auto& p = r.serve.at_stroke_plane.position;
  return fmt::format("serve {:3d}: stroke point ({:.2f}, {:.2f}, {:.2f}){} plans {:3d}: {}",
                     r.serve.index, p.x(), p.y(), p.z(), o.reachable ? "" : " (unreachable)",
                     r.counters.plans, what);
}

}  // namespace tt::rally
