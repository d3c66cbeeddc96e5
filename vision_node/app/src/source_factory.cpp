#include "source_factory.hpp"

#include <filesystem>

#include "tt/capture/capture_config.hpp"
#include "tt/capture/live_source.hpp"
#include "tt/capture/recording.hpp"
#include "tt/core/config.hpp"

#if TT_HAVE_SYNTHETIC_STEREO
#include "tt/ball/config.hpp"
#include "tt/synthetic_stereo/evaluator.hpp"
#include "tt/synthetic_stereo/serve_paths.hpp"
#include "tt/synthetic_stereo/synthetic_source.hpp"
#endif

namespace tt::vision_app {
namespace {

#if TT_HAVE_SYNTHETIC_STEREO
Accuracy toAccuracy(const synthetic_stereo::Evaluation& e) {
  Accuracy a;
  a.observations = e.observations;
  a.false_observations = e.false_observations;
  a.gross_errors = e.gross_errors;
  a.scored = e.scored;
  a.rms_m = e.rms_m;
  a.p50_m = e.p50_m;
  a.p95_m = e.p95_m;
  a.max_m = e.max_m;
  for (int i = 0; i < 3; ++i) {
    a.bias_m[static_cast<std::size_t>(i)] = e.bias_m[i];
    a.rms_axis_m[static_cast<std::size_t>(i)] = e.rms_axis_m[i];
  }
  a.detectable = e.detectable;
  a.detected = e.detected;
  return a;
}

std::optional<Accuracy> score(const std::vector<synthetic_stereo::FrameTruth>& truth,
                              const std::vector<ObservedFrame>& observed) {
  std::vector<synthetic_stereo::ObservedPoint> points;
  points.reserve(observed.size());
  for (const ObservedFrame& o : observed) {
    points.push_back({o.frame_id, o.position});
  }
  return toAccuracy(synthetic_stereo::evaluate(truth, points));
}
#endif

}  // namespace

SourceBundle makeSource(const AppOptions& options, const camera::StereoRig& rig) {
  SourceBundle bundle;
  if (options.source == "live") {
    const capture::CaptureConfig capture =
        capture::loadCaptureConfig(options.config_dir + "/capture.yaml");
    bundle.source = std::make_unique<capture::LiveStereoSource>(capture.live);
    return bundle;
  }
  if (options.source == "recorded") {
    if (options.recording.empty()) {
      throw capture::SourceError("--source recorded needs --recording FOLDER");
    }
    bundle.source = std::make_unique<capture::RecordedSource>(
        capture::RecordedSourceSettings{options.recording, options.realtime, options.realtime});
#if TT_HAVE_SYNTHETIC_STEREO
    const std::string truth_path = options.recording + "/truth.csv";
    if (std::filesystem::exists(truth_path) && !options.realtime) {
      auto truth = std::make_shared<std::vector<synthetic_stereo::FrameTruth>>(
          synthetic_stereo::readTruthCsv(truth_path));
      bundle.evaluate = [truth](const std::vector<ObservedFrame>& observed) {
        return score(*truth, observed);
      };
    }
#endif
    return bundle;
  }
  if (options.source != "synthetic") {
    throw capture::SourceError("unknown source '" + options.source +
                               "' (synthetic, recorded or live)");
  }
#if TT_HAVE_SYNTHETIC_STEREO
  synthetic_stereo::RenderSettings render =
      synthetic_stereo::loadRenderSettings(options.config_dir + "/synthetic_stereo.yaml");
  if (options.noise_sigma >= 0.0) {
    render.noise_sigma = options.noise_sigma;
  }
  if (options.drop_probability >= 0.0) {
    render.drop_probability = options.drop_probability;
  }
  if (options.ambient_light >= 0.0) {
    render.ambient_light = options.ambient_light;
  }
  render.seed = options.seed;
  const ball::BallConfig ball = ball::loadBallConfig(options.config_dir + "/ball.yaml");
  ball::ServeRange range = ball.serve;
  if (options.speed_min > 0.0) {
    range.speed.min = options.speed_min;
  }
  if (options.speed_max > 0.0) {
    range.speed.max = options.speed_max;
  }
  synthetic_stereo::ServeSchedule schedule;
  schedule.serves = options.serves;
  schedule.seed = options.seed;
  double duration = 0.0;
  auto paths = synthetic_stereo::makeServePaths(ball.model, range, schedule, duration);
  auto source = std::make_unique<synthetic_stereo::SyntheticStereoSource>(
      rig, render, std::move(paths), duration, options.realtime, monotonicNow());
  synthetic_stereo::SyntheticStereoSource* raw = source.get();
  bundle.evaluate = [raw](const std::vector<ObservedFrame>& observed) {
    return score(raw->truth(), observed);
  };
  bundle.render_time_total = [raw]() { return raw->renderTime(); };
  bundle.overruns = [raw]() { return raw->overruns(); };
  if (!options.record_to.empty()) {
    const std::string path = options.record_to + "/truth.csv";
    bundle.finish = [raw, path]() { synthetic_stereo::writeTruthCsv(path, raw->truth()); };
  }
  bundle.source = std::move(source);
  return bundle;
#else
  (void)rig;
  throw capture::SourceError(
      "this build has no synthetic source (sim/ not built); use --source recorded or live");
#endif
}

}  // namespace tt::vision_app
