#include "tt/motion_app/pipeline_component.hpp"

#include <fmt/format.h>

#include "tt/kinematics/arm_model.hpp"
#include "tt/pipeline/pipeline.hpp"

namespace tt::motion_app {
namespace {

class PipelineComponent final : public PipelineComponentApi {
 public:
  PipelineComponent(const std::string& dir, const Clock& clock)
      : config_(pipeline::loadPipelineConfig(dir + "/pipeline.yaml")),
        arm_(kinematics::ArmModel::loadFile(dir + "/robot.yaml")),
        mailbox_(static_cast<std::size_t>(config_.trajectory_capacity)),
        // The servo's lead (3 cycles of 3 ms, config/can.yaml) only shifts the
        // latency metric's "on the bus" time.
        source_(mailbox_, clock, arm_.ready(), 9 * kNanosPerMilli),
        pipeline_(config_, loadModels(dir), arm_, mailbox_, source_, clock) {}

  [[nodiscard]] const char* name() const noexcept override { return "pipeline"; }
  servo::ReferenceSource& referenceSource() noexcept override { return source_; }

  void onObservation(const link::DeliveredObservation& d) noexcept override {
    estimation::Observation o;
    o.stamp = d.observation.capture_time;
    o.position = {d.observation.position_m[0], d.observation.position_m[1],
                  d.observation.position_m[2]};
    pipeline_.onObservation(o);
  }
  void poll(Nanos now) noexcept override { pipeline_.poll(now); }

  void report(std::ostream& out) const override {
    const auto& c = pipeline_.counters();
    const auto us = [](const servo::SampleRing& r) {
      const auto s = r.summary();
      return fmt::format("p50 {:.0f} us max {:.0f} us", s.p50 * 1e-3, s.max * 1e-3);
    };
    const auto& l = pipeline_.latency();
    out << fmt::format(
        "pipeline: state {}, tracked {}, reachable {}, struck {}; not played: no stroke point {}, "
        "not reachable {}, plan failed {}, limits {}; plans {}; estimate {}, plan {}, "
        "publish->bus {}, observation->bus {}\n",
        pipeline::toString(pipeline_.state()), c.tracked, c.reachable, c.struck, c.no_stroke_point,
        c.not_reachable, c.plan_failed, c.limits, c.plans, us(l.estimate), us(l.plan),
        us(l.publish_to_bus), us(l.observation_to_bus));
  }

 private:
  static pipeline::PipelineModels loadModels(const std::string& dir) {
    pipeline::PipelineModels m;
    m.ball = ball::loadBallConfig(dir + "/ball.yaml");
    m.strokes = strike::loadStrokeSettings(dir + "/strokes.yaml");
    return m;
  }

  pipeline::PipelineConfig config_;
  kinematics::ArmModel arm_;
  pipeline::TrajectoryMailbox mailbox_;
  pipeline::PlanReferenceSource source_;
  pipeline::Pipeline pipeline_;
};

}  // namespace

std::unique_ptr<PipelineComponentApi> makePipelineComponent(const std::string& config_dir,
                                                            const Clock& clock) {
  return std::make_unique<PipelineComponent>(config_dir, clock);
}

}  // namespace tt::motion_app
