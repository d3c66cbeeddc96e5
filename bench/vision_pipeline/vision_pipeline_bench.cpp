// Figures of the vision pipeline on the synthetic benchmark, printed as a
// table (docs/benchmarks/vision_pipeline.md):
//  1. 3D RMS error against ground truth, serves at 4..10 m/s, default noise,
//     as fast as possible (issue 5 goal <= 2 mm; the paper: < 5 mm); the same
//     serves under harsh single-lamp lighting for the record;
//  2. latency from capture time (mid-exposure) to the observation decoded by
//     a link consumer on the loopback interface, real time at 125 fps, p50
//     and p99 (an upper bound of "leaving the socket"), and capture ->
//     publish() returned;
//  3. render time per stereo pair of the synthetic source.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <mutex>
#include <vector>

#include "tt/link/consumer.hpp"
#include "tt/vision_app/app.hpp"

namespace {

using tt::vision_app::AppOptions;
using tt::vision_app::RunReport;

void printAccuracy(const char* name, const RunReport& r) {
  if (!r.accuracy) {
    fmt::print("{}: no accuracy (no truth)\n", name);
    return;
  }
  const auto& a = *r.accuracy;
  fmt::print(
      "{:<28} rms {:6.3f} mm  p50 {:6.3f}  p95 {:6.3f}  max {:6.3f} mm  n={:<5} recall {:.2f} % "
      "({}/{})  false {}  bias z {:+.3f} mm\n",
      name, 1e3 * a.rms_m, 1e3 * a.p50_m, 1e3 * a.p95_m, 1e3 * a.max_m, a.scored,
      a.detectable > 0 ? 100.0 * static_cast<double>(a.detected) / static_cast<double>(a.detectable)
                       : 0.0,
      a.detected, a.detectable, a.false_observations, 1e3 * a.bias_m[2]);
}

}  // namespace

namespace {
int run(int argc, char** argv) {
  CLI::App cli{"vision pipeline figures on the synthetic benchmark"};
  int serves = 20;
  int realtime_serves = 3;
  std::uint64_t seed = 100;
  std::string config_dir = TT_CONFIG_DIR;
  cli.add_option("--serves", serves, "serves for the accuracy run")->check(CLI::Range(1, 10000));
  cli.add_option("--realtime-serves", realtime_serves, "serves for the latency run")
      ->check(CLI::Range(1, 1000));
  // CLI11 reads "-1" into an unsigned seed as 2^64 - 1 and "" as 0.
  cli.add_option("--seed", seed, "first serve seed")->check(CLI::NonNegativeNumber);
  cli.add_option("--config-dir", config_dir, "config folder")->check(CLI::ExistingDirectory);
  CLI11_PARSE(cli, argc, argv);

  AppOptions o;
  o.config_dir = config_dir;
  o.serves = serves;
  o.seed = seed;
  o.realtime = false;
  o.publish = false;
  o.speed_min = 4.0;
  o.speed_max = 10.0;
  fmt::print(stderr, "accuracy run: {} serves at 4..10 m/s, as fast as possible\n", serves);
  const RunReport accuracy = tt::vision_app::runVision(o);
  fmt::print(stderr, "harsh-lighting run (ambient 0.3)\n");
  AppOptions harsh = o;
  harsh.ambient_light = 0.3;
  const RunReport harsh_report = tt::vision_app::runVision(harsh);

  fmt::print(stderr, "latency run: {} serves in real time, loopback link consumer\n",
             realtime_serves);
  tt::MonotonicClock clock;
  tt::link::ConsumerConfig consumer_config;
  consumer_config.port = 0;
  tt::link::Consumer consumer(consumer_config, clock);
  std::mutex mutex;
  std::vector<double> link_latency_ms;
  link_latency_ms.reserve(1 << 16);
  consumer.setObservationCallback([&](const tt::link::DeliveredObservation& d) {
    const std::lock_guard<std::mutex> lock(mutex);
    link_latency_ms.push_back(1e-6 * static_cast<double>(d.receive_time - d.sender_capture_time));
  });
  consumer.start();
  AppOptions rt = o;
  rt.serves = realtime_serves;
  rt.seed = seed + 1000;
  rt.realtime = true;
  rt.publish = true;
  rt.motion_host = "127.0.0.1";
  rt.motion_port = consumer.port();
  const RunReport realtime = tt::vision_app::runVision(rt);
  consumer.stop();
  tt::vision_app::Distribution link;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    link = tt::vision_app::Distribution::of(link_latency_ms);
  }

  fmt::print("\n== vision pipeline on the synthetic benchmark ==\n");
  printAccuracy("accuracy (default scene)", accuracy);
  printAccuracy("accuracy (harsh lighting)", harsh_report);
  if (accuracy.accuracy) {
    fmt::print("  ratio rms / goal 2 mm = {:.3f};  rms / paper 5 mm = {:.3f}\n",
               1e3 * accuracy.accuracy->rms_m / 2.0, 1e3 * accuracy.accuracy->rms_m / 5.0);
  }
  fmt::print(
      "latency capture -> decoded by consumer (real time): p50 {:.3f} ms  p99 {:.3f} ms  "
      "max {:.3f} ms  n={}\n",
      link.p50, link.p99, link.max, link.count);
  fmt::print("latency capture -> publish() returned:            p50 {:.3f} ms  p99 {:.3f} ms\n",
             realtime.latency_ms.p50, realtime.latency_ms.p99);
  fmt::print(
      "  (capture time is mid-exposure; a synthetic frame exists 1 ms later, at the end\n"
      "   of its 2 ms exposure, then is rendered: render time is part of the latency)\n");
  fmt::print("render per stereo pair (fast run): p50 {:.3f} ms  p99 {:.3f} ms  mean {:.3f} ms\n",
             accuracy.render_pair_ms.p50, accuracy.render_pair_ms.p99,
             accuracy.render_pair_ms.mean);
  fmt::print(
      "processing per pair (fast run): roi p50 {:.3f} ms (n={}), full-frame p50 {:.3f} ms "
      "(n={})\n",
      accuracy.pair_roi_ms.p50, accuracy.pair_roi_ms.count, accuracy.pair_full_ms.p50,
      accuracy.pair_full_ms.count);
  fmt::print("real-time run: triggers lost to overrun {}\n", realtime.source_overruns);
  fmt::print("pairs {} unpaired {} late {}; published {} dropped {}\n", realtime.pairing.pairs,
             realtime.pairing.unpaired[0] + realtime.pairing.unpaired[1],
             realtime.pairing.late[0] + realtime.pairing.late[1], realtime.published,
             realtime.publish_dropped);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", "tt_vision_pipeline_bench", e.what());
    return 1;
  }
}
