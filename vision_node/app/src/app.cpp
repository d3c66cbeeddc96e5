#include "tt/vision_app/app.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <numeric>
#include <ostream>

#include "source_factory.hpp"
#include "tt/capture/capture_config.hpp"
#include "tt/capture/recording.hpp"
#include "tt/core/config.hpp"
#include "tt/detection/detector_config.hpp"
#include "tt/link/link_config.hpp"
#include "tt/link/producer.hpp"
#include "tt/stereo/stereo_config.hpp"
#include "tt/vision_app/world_epoch.hpp"

namespace tt::vision_app {

Distribution Distribution::of(std::vector<double> values) {
  Distribution d;
  d.count = values.size();
  if (values.empty()) {
    return d;
  }
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) {
    const auto i =
        static_cast<std::size_t>(std::lround(q * static_cast<double>(values.size() - 1)));
    return values[std::min(i, values.size() - 1)];
  };
  d.p50 = at(0.5);
  d.p99 = at(0.99);
  d.max = values.back();
  d.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  return d;
}

namespace {

// Observations per serve window (world time of the capture stamp); windows
// are in launch order and do not overlap.
std::vector<ServeCount> countPerServe(const std::vector<ServeWindow>& windows,
                                      const std::vector<ObservedFrame>& observed, Nanos epoch) {
  std::vector<ServeCount> counts;
  counts.reserve(windows.size());
  for (const ServeWindow& w : windows) {
    counts.push_back({w, 0});
  }
  for (const ObservedFrame& o : observed) {
    const double t = worldTimeOf(o.capture_time, epoch);
    const auto it =
        std::upper_bound(counts.begin(), counts.end(), t,
                         [](double v, const ServeCount& c) { return v < c.window.start_s; });
    if (it != counts.begin() && t <= (it - 1)->window.end_s) {
      ++(it - 1)->observations;
    }
  }
  return counts;
}

}  // namespace

void writeObservationsCsv(const std::string& path,
                          const std::vector<wire::Observation>& observations,
                          std::optional<Nanos> world_epoch) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) {
    throw std::runtime_error("cannot write the observations file '" + path + "'");
  }
  out << "sequence,capture_time_ns,world_t_s,x,y,z,position_sigma_m,reprojection_error_px\n";
  for (const wire::Observation& o : observations) {
    const std::string world =
        world_epoch ? fmt::format("{:.9f}", worldTimeOf(o.capture_time, *world_epoch)) : "";
    out << fmt::format("{},{},{},{:.6f},{:.6f},{:.6f},{:.3e},{:.4f}\n", o.sequence, o.capture_time,
                       world, o.position_m[0], o.position_m[1], o.position_m[2], o.position_sigma_m,
                       o.reprojection_error_px);
  }
  if (!out) {
    throw std::runtime_error("write to '" + path + "' failed");
  }
}

RunReport runVision(const AppOptions& options) {
  RunReport report;
  const std::string& dir = options.config_dir;
  const camera::StereoRig rig = camera::loadStereoRig(dir + "/cameras.yaml");
  const detection::DetectorConfig detector = detection::loadDetectorConfig(dir + "/vision.yaml");
  const stereo::StereoConfig stereo = stereo::loadStereoConfig(dir + "/vision.yaml");
  const capture::CaptureConfig capture = capture::loadCaptureConfig(dir + "/capture.yaml");
  link::ProducerConfig producer_config = link::loadLinkConfig(dir + "/link.yaml").producer;
  if (!options.motion_host.empty()) {
    producer_config.host = options.motion_host;
  }
  if (options.motion_port > 0) {
    producer_config.port = static_cast<std::uint16_t>(options.motion_port);
  }

  SourceBundle bundle = makeSource(options, rig);
  report.source = bundle.source->description();
  if (!bundle.note.empty()) {
    report.source += "; " + bundle.note;
  }
  std::unique_ptr<capture::RecordingWriter> writer;
  if (!options.record_to.empty()) {
    writer = std::make_unique<capture::RecordingWriter>(options.record_to);
  }
  capture::PairAssembler assembler(capture.pairing);
  VisionPipeline pipeline(rig, detector, stereo, TrackerSettings{});
  MonotonicClock clock;
  std::unique_ptr<link::Producer> producer;
  if (options.publish) {
    producer = std::make_unique<link::Producer>(producer_config, clock);
    producer->start();
  }

  // Preallocated result storage: the loop below must not allocate per frame.
  constexpr std::size_t kReserve = 1 << 17;
  std::vector<double> pair_ms;
  std::vector<double> roi_ms;
  std::vector<double> full_ms;
  std::vector<double> tri_us;
  std::vector<double> render_ms;
  std::vector<double> latency_ms;
  std::vector<ObservedFrame> observed;
  for (auto* v : {&pair_ms, &roi_ms, &full_ms, &tri_us, &render_ms, &latency_ms}) {
    v->reserve(kReserve);
  }
  observed.reserve(kReserve);
  const bool keep_observations = options.keep_observations || !options.observations_out.empty();
  if (keep_observations) {
    report.observations.reserve(kReserve);
  }

  capture::Frame frame;
  capture::StereoPair pair;
  wire::Observation observation;
  PairTiming timing;
  if (bundle.start_world_clock) {
    // Last step of start-up: the world clock's origin on the capture clock,
    // written before the first frame so motion_node's side can rely on it.
    const Nanos epoch = bundle.start_world_clock();
    writeWorldEpoch(bundle.world_epoch_file, epoch);
    report.world_epoch = epoch;
    report.world_epoch_file = bundle.world_epoch_file;
    fmt::print(stderr,
               "vision_node: world t = 0 is capture-clock (CLOCK_MONOTONIC) {} ns, {}; "
               "written to {}\n",
               epoch,
               options.realtime
                   ? fmt::format("{:.3f} s from now", toSeconds(epoch - monotonicNow()))
                   : std::string("now (--fast: virtual stamps run ahead)"),
               bundle.world_epoch_file);
  }
  Nanos last_render_total = 0;
  const Nanos wall_start = monotonicNow();
  Nanos last_progress = wall_start;
  for (;;) {
    const capture::ReadStatus status = bundle.source->read(frame);
    if (status == capture::ReadStatus::kEndOfStream) {
      break;
    }
    if (status == capture::ReadStatus::kError) {
      report.source_error = true;
      report.error = bundle.source->lastError();
      break;
    }
    if (writer) {
      writer->write(frame);
    }
    if (!assembler.push(frame, pair)) {
      continue;
    }
    if (pipeline.process(pair, observation, timing)) {
      if (producer) {
        const link::PublishResult result = producer->publish(observation);
        if (result == link::PublishResult::kQueued) {
          ++report.published;
          latency_ms.push_back(1e-6 * static_cast<double>(clock.now() - observation.capture_time));
        } else {
          ++report.publish_dropped;
        }
      }
      if (keep_observations) {
        report.observations.push_back(observation);
      }
      observed.push_back({pair.frame_id, observation.capture_time,
                          Eigen::Vector3d(observation.position_m[0], observation.position_m[1],
                                          observation.position_m[2])});
    }
    const double total_ms = 1e-6 * static_cast<double>(timing.total);
    pair_ms.push_back(total_ms);
    (timing.used_roi ? roi_ms : full_ms).push_back(total_ms);
    if (timing.triangulate > 0) {
      tri_us.push_back(1e-3 * static_cast<double>(timing.triangulate));
    }
    if (bundle.render_time_total) {
      const Nanos total = bundle.render_time_total();
      render_ms.push_back(1e-6 * static_cast<double>(total - last_render_total));
      last_render_total = total;
    }
    const Nanos now = monotonicNow();
    if (!options.quiet && now - last_progress > 2 * kNanosPerSecond) {
      last_progress = now;
      fmt::print(stderr, "vision_node: {} pairs, {} observations, {:.1f} s",
                 pipeline.counts().pairs, pipeline.counts().observations,
                 toSeconds(now - wall_start));
      if (report.world_epoch) {
        // The world time of the last pair tells where in the rally we are.
        fmt::print(stderr, ", world t {:.1f} s",
                   toSeconds(pair.capture_time - *report.world_epoch));
      }
      fmt::print(stderr, "\n");
    }
  }
  assembler.flush();
  report.wall_s = toSeconds(monotonicNow() - wall_start);
  if (bundle.finish) {
    bundle.finish();
  }
  if (producer) {
    // Let the last observations leave before closing.
    const Nanos deadline = monotonicNow() + 200 * kNanosPerMilli;
    while (producer->pendingBytes() > 0 && monotonicNow() < deadline) {
      sleepUntil(monotonicNow() + kNanosPerMilli);
    }
    producer->stop();
  }
  report.pairing = assembler.stats();
  report.source_overruns = bundle.overruns ? bundle.overruns() : 0;
  report.counts = pipeline.counts();
  report.pair_ms = Distribution::of(pair_ms);
  report.pair_roi_ms = Distribution::of(roi_ms);
  report.pair_full_ms = Distribution::of(full_ms);
  report.triangulate_us = Distribution::of(tri_us);
  report.render_pair_ms = Distribution::of(render_ms);
  report.latency_ms = Distribution::of(latency_ms);
  if (bundle.evaluate) {
    report.accuracy = bundle.evaluate(observed);
  }
  if (report.world_epoch) {
    report.per_serve = countPerServe(bundle.serve_windows, observed, *report.world_epoch);
  }
  if (!options.observations_out.empty()) {
    writeObservationsCsv(options.observations_out, report.observations, report.world_epoch);
  }
  return report;
}

void printReport(const RunReport& r, std::ostream& out) {
  const auto dist = [&](const char* name, const Distribution& d, const char* unit) {
    if (d.count > 0) {
      fmt::print(out, "  {:<34} n={:<6} p50={:.3f} p99={:.3f} max={:.3f} mean={:.3f} {}\n", name,
                 d.count, d.p50, d.p99, d.max, d.mean, unit);
    }
  };
  fmt::print(out, "vision_node summary ({:.2f} s wall)\n  source: {}\n", r.wall_s, r.source);
  if (r.world_epoch) {
    fmt::print(out, "  world t = 0 at capture-clock {} ns (in {})\n", *r.world_epoch,
               r.world_epoch_file);
  }
  if (!r.per_serve.empty()) {
    std::vector<double> counts;
    std::string unseen;
    for (const ServeCount& c : r.per_serve) {
      counts.push_back(static_cast<double>(c.observations));
      if (c.observations == 0) {
        unseen += fmt::format(" {}", c.window.serve);
      }
    }
    const Distribution d = Distribution::of(counts);
    fmt::print(out,
               "  observations per serve ({} serves): min {:.0f} median {:.0f} max {:.0f}; "
               "serves without any:{}\n",
               d.count, *std::min_element(counts.begin(), counts.end()), d.p50, d.max,
               unseen.empty() ? " none" : unseen);
  }
  if (r.source_error) {
    fmt::print(out, "  SOURCE ERROR: {}\n", r.error);
  }
  const auto& p = r.pairing;
  fmt::print(out, "  frames in {}, pairs {}, unpaired left {} right {}, late left {} right {}\n",
             p.frames_in, p.pairs, p.unpaired[0], p.unpaired[1], p.late[0], p.late[1]);
  if (r.source_overruns > 0) {
    fmt::print(out, "  triggers lost to overrun (fell behind real time): {}\n", r.source_overruns);
  }
  const auto& c = r.counts;
  fmt::print(out,
             "  searches: roi {} full-frame {}; detected left {} right {} both {}; "
             "observations {}\n",
             c.roi_searches, c.full_frame_searches, c.detected[0], c.detected[1], c.both_detected,
             c.observations);
  fmt::print(out,
             "  stereo: ok {} epipolar-mismatch {} degenerate {} behind {} outside-volume {} "
             "reprojection {}\n",
             c.stereo_status[0], c.stereo_status[1], c.stereo_status[2], c.stereo_status[3],
             c.stereo_status[4], c.stereo_status[5]);
  dist("per pair (detect x2 + triangulate)", r.pair_ms, "ms");
  dist("  pairs with ROI prediction", r.pair_roi_ms, "ms");
  dist("  pairs searched full-frame", r.pair_full_ms, "ms");
  dist("triangulation", r.triangulate_us, "us");
  dist("render (synthetic, both images)", r.render_pair_ms, "ms");
  dist("latency capture -> published", r.latency_ms, "ms");
  fmt::print(out, "  published {}, not sent {}\n", r.published, r.publish_dropped);
  if (r.accuracy) {
    const Accuracy& a = *r.accuracy;
    fmt::print(out,
               "  accuracy vs truth: rms {:.2f} mm, p50 {:.2f} mm, p95 {:.2f} mm, max {:.2f} mm "
               "over {} observations\n",
               1e3 * a.rms_m, 1e3 * a.p50_m, 1e3 * a.p95_m, 1e3 * a.max_m, a.scored);
    fmt::print(
        out, "    per axis rms x {:.2f} y {:.2f} z {:.2f} mm; bias x {:.2f} y {:.2f} z {:.2f} mm\n",
        1e3 * a.rms_axis_m[0], 1e3 * a.rms_axis_m[1], 1e3 * a.rms_axis_m[2], 1e3 * a.bias_m[0],
        1e3 * a.bias_m[1], 1e3 * a.bias_m[2]);
    fmt::print(out, "    recall {}/{} = {:.2f} %, false observations {} (gross errors {})\n",
               a.detected, a.detectable,
               a.detectable > 0
                   ? 100.0 * static_cast<double>(a.detected) / static_cast<double>(a.detectable)
                   : 0.0,
               a.false_observations, a.gross_errors);
  }
}

}  // namespace tt::vision_app
