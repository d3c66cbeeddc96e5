// Planning cost of one re-plan of the pipeline: the return plan (tt_strike)
// and the joint-space stroke with backswing (planJointStroke) for the true
// stroke points of world.yaml's first 16 serves; the reference is session 1's
// Cartesian planner (planStroke, CLIK-tracked racket path) on the same requests.
#include <benchmark/benchmark.h>

#include <vector>

#include "tt/geometry/euler_zyz.hpp"
#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/kinematics/joint_stroke.hpp"
#include "tt/kinematics/stroke.hpp"
#include "tt/rally/rally.hpp"
#include "tt/strike/return_planner.hpp"

namespace {

using namespace tt;

struct Setup {
  rally::RallySim sim{[] {
    rally::RallySettings s;
    s.config_dir = TT_CONFIG_DIR;
    return s;
  }()};
  strike::ReturnPlanner planner{sim.models().ball.model, sim.models().ball.racket,
                                sim.models().strokes};
  std::vector<strike::PlanRequest> returns;
  std::vector<kinematics::StrokeRequest> strokes;

  Setup() {
    const auto& arm = sim.arm();
    const kinematics::Matrix3 ready = kinematics::readyRacketPose(arm).linear();
    kinematics::Vector3 ready_euler;
    (void)geometry::zyzFromRotation(ready, ready_euler);
    for (int i = 0; i < 16; ++i) {
      strike::PlanRequest r;
      r.incoming = world::planServe(sim.world(), i).at_stroke_plane;
      r.target = sim.pipelineConfig().target;
      r.pattern = sim.pipelineConfig().pattern;
      returns.push_back(r);
      const strike::StrikePlan p = planner.plan(r);
      kinematics::StrokeRequest s;
      s.stroke_time = sim.pipelineConfig().approach_time_s;
      s.backswing_time = sim.pipelineConfig().backswing_time_s;
      s.position = p.racket_position;
      (void)geometry::zyzFromRotationNear(
          kinematics::nearestFaceRotation(p.racket_rotation, ready, true), ready_euler,
          s.euler_zyz);
      s.linear_velocity = p.racket_velocity;
      s.angular_velocity = p.racket_angular_velocity;
      strokes.push_back(s);
    }
  }
};

Setup& setup() {
  static Setup s;
  return s;
}

void BM_ReturnPlan(benchmark::State& state) {
  Setup& s = setup();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.planner.plan(s.returns[i++ % s.returns.size()]));
  }
}
BENCHMARK(BM_ReturnPlan)->Unit(benchmark::kMicrosecond);

void BM_PlanJointStroke(benchmark::State& state) {
  Setup& s = setup();
  kinematics::JointStrokeWorkspace ws;
  kinematics::JointTrajectory traj(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::planJointStroke(s.sim.arm(),
                                                         kinematics::JointStrokeSettings{}, ws,
                                                         s.strokes[i++ % s.strokes.size()], traj));
  }
}
BENCHMARK(BM_PlanJointStroke)->Unit(benchmark::kMicrosecond);

// Reference: session 1's Cartesian planner on the same requests (it refuses
// them for the limits, but does the whole CLIK-tracked path first).
void BM_PlanStrokeCartesianReference(benchmark::State& state) {
  Setup& s = setup();
  kinematics::StrokeWorkspace ws;
  kinematics::JointTrajectory traj(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::planStroke(s.sim.arm(), kinematics::StrokeSettings{}, ws,
                                                    s.strokes[i++ % s.strokes.size()], traj));
  }
}
BENCHMARK(BM_PlanStrokeCartesianReference)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
