#include "tt/pipeline/pipeline_config.hpp"

#include "tt/core/config.hpp"

namespace tt::pipeline {

PipelineConfig loadPipelineConfig(const std::string& path) {
  const auto root = tt::config::Reader::loadFile(path);
  const auto p = root.child("pipeline");
  PipelineConfig c;
  c.commit_time_s = p.get<double>("commit_time_s", 0.0, 1.0);
  c.approach_time_s = p.get<double>("approach_time_s", 0.05, 2.0);
  c.backswing_time_s = p.getOr<double>("backswing_time_s", 0.0, 0.0, 1.0);
  if (c.backswing_time_s >= c.approach_time_s) {
    p.fail("backswing_time_s", "must be shorter than approach_time_s");
  }
  c.replan_delay_s = p.getOr<double>("replan_delay_s", 0.02, 0.0, 0.2);
  c.min_stroke_time_s = p.get<double>("min_stroke_time_s", 0.05, 1.0);
  if (c.min_stroke_time_s > c.approach_time_s) {
    p.fail("min_stroke_time_s", "must not exceed approach_time_s");
  }
  const auto target = p.getVector<double>("target", 2);
  c.target = {target[0], target[1]};
  if (!(c.target.x() < 0.0 && c.target.x() > -1.37 && std::abs(c.target.y()) < 0.7625)) {
    p.fail("target", "must lie on the opponent's half (x in (-1.37, 0), |y| < 0.7625)");
  }
  const std::string pattern =
      p.getEnum("pattern", {"push_block", "chop", "loop", "drive", "smash"});
  c.pattern = *strike::patternFromString(pattern);
  c.reach_fraction = p.get<double>("reach_fraction", 0.1, 1.0);
  c.max_prediction_sigma_m = p.get<double>("max_prediction_sigma_m", 1e-4, 1.0);
  c.trajectory_capacity = p.get<int>("trajectory_capacity", 64, 100000);
  root.finish();
  return c;
}

}  // namespace tt::pipeline
