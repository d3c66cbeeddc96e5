#include "source_factory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "tt/capture/capture_config.hpp"
#include "tt/capture/live_source.hpp"
#include "tt/capture/recording.hpp"
#include "tt/core/config.hpp"
#include "tt/vision_app/world_epoch.hpp"

#if TT_HAVE_SYNTHETIC_STEREO
#include "tt/ball/config.hpp"
#include "tt/synthetic_stereo/evaluator.hpp"
#include "tt/synthetic_stereo/serve_paths.hpp"
#include "tt/synthetic_stereo/synthetic_source.hpp"
#include "tt/synthetic_stereo/world_paths.hpp"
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

// world_sim's serves on the world clock; the session ends with the last
// serve's truth.
std::vector<synthetic_stereo::ScheduledPath> worldPaths(const AppOptions& options,
                                                        const ball::BallModel& model,
                                                        double& duration, std::string& note,
                                                        std::vector<ServeWindow>& windows) {
  namespace fs = std::filesystem;
  if (options.world_dir.empty()) {
    throw capture::SourceError("--source world needs --truth DIR (world_sim serve's output)");
  }
  if (!options.record_to.empty()) {
    // A folder that does not exist yet cannot be the (existing) truth folder.
    std::error_code error;
    if (fs::equivalent(options.record_to, options.world_dir, error) && !error) {
      throw capture::SourceError("--record " + options.record_to +
                                 " would overwrite the world truth in --truth " +
                                 options.world_dir + ": record elsewhere");
    }
  }
  if (options.world_start_delay_s < 0.0 || !std::isfinite(options.world_start_delay_s)) {
    throw capture::SourceError("--world-start-delay-s must be >= 0");
  }
  synthetic_stereo::WorldServePaths world =
      synthetic_stereo::loadWorldServePaths(options.world_dir, model);
  duration = world.end_s;
  for (const synthetic_stereo::WorldServe& serve : world.serves) {
    windows.push_back({serve.index, serve.launch_s, serve.drawn_end_s});
  }
  note = fmt::format(
      "world serves from {} ({} serves, world time 0 to {:.3f} s, truth matches the "
      "re-simulated flights within {:.1f} um)",
      options.world_dir, world.serves.size(), world.end_s, 1e6 * world.max_truth_deviation_m);
  return std::move(world.paths);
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
  if (options.source != "synthetic" && options.source != "world") {
    throw capture::SourceError("unknown source '" + options.source +
                               "' (synthetic, world, recorded or live)");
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
  std::vector<synthetic_stereo::ScheduledPath> paths;
  double duration = 0.0;
  if (options.source == "world") {
    paths = worldPaths(options, ball.model, duration, bundle.note, bundle.serve_windows);
  } else {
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
    paths = synthetic_stereo::makeServePaths(ball.model, range, schedule, duration);
  }
  if (options.duration_s > 0.0) {
    duration = options.duration_s;
    // Serves launched after the cut are not part of this session.
    auto& w = bundle.serve_windows;
    w.erase(std::remove_if(w.begin(), w.end(),
                           [duration](const ServeWindow& s) { return s.start_s >= duration; }),
            w.end());
  }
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
  if (options.source == "world") {
    bundle.world_epoch_file =
        (std::filesystem::path(options.world_dir) / kWorldEpochFileName).string();
    const Nanos delay = options.realtime ? fromSeconds(options.world_start_delay_s) : 0;
    bundle.start_world_clock = [raw, delay]() {
      // Real time: trigger k exposes from epoch + k / fps, so the session
      // axis is the world clock. Fast: virtual stamps from now on.
      const Nanos epoch = monotonicNow() + delay;
      raw->startAt(epoch);
      return epoch;
    };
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
