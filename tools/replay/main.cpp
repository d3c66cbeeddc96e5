// tt_replay: streams a track file (motion_node --record output, or CSV
// t,x,y,z) or a generated serve to a motion_node. See docs/link.md.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <iostream>

#include "tt/core/cli_checks.hpp"
#include "tt/core/config.hpp"
#include "tt/core/log.hpp"
#include "tt/link/link_config.hpp"
#include "tt/link/producer.hpp"
#include "tt/link/replay.hpp"
#include "tt/link/track_file.hpp"
#include "tt/replay/serve_track.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onSignal(int /*signal*/) {
  g_stop.store(true);
}
}  // namespace

// Errors of the run are caught below; CLI11 throws before that only for a
// programming error (a duplicate option), which std::terminate reports.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"tt_replay: stream a recorded, CSV or generated ball track to a motion_node"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::string track_path;
  std::string config_dir = "config";
  std::string host;
  int port = -1;
  std::string node_name = "tt_replay";
  bool generate = false;
  std::uint64_t seed = 1;
  double speed = 1.0;
  bool fast = false;
  int loops = 1;
  bool loop_forever = false;
  int print_every = 10;
  double wait_s = 10.0;
  std::string log_level = "info";
  app.add_option("track", track_path, "track file: motion_node recording or CSV t,x,y,z");
  auto* gen = app.add_flag("--generate-serve", generate, "stream a generated serve instead");
  // CLI11 reads "-1" into an unsigned seed as 2^64 - 1 and "" as 0.
  app.add_option("--seed", seed, "serve generator seed")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->needs(gen);
  app.add_option("--config-dir", config_dir, "folder with link.yaml and ball.yaml")
      ->capture_default_str();
  app.add_option("--host", host, "motion_node address (overrides link.yaml)")
      ->check(tt::cli::nonEmpty());
  app.add_option("--port", port, "motion_node port (overrides link.yaml)")
      ->check(CLI::Range(1, 65535));
  app.add_option("--node-name", node_name, "name in the hello")->capture_default_str();
  app.add_option("--speed", speed, "time scale of the original timing (2 = twice as fast)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->check(finite);
  app.add_flag("--fast", fast, "as fast as possible (no timing), losing nothing");
  app.add_option("--loops", loops, "passes over the track")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--loop", loop_forever, "repeat until SIGINT/SIGTERM");
  app.add_option("--print-every", print_every, "print every Nth sent observation (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--wait", wait_s, "seconds to wait for the motion_node connection")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->check(finite);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (generate == !track_path.empty()) {
    std::cerr << "tt_replay: give either a track file or --generate-serve\n";
    return 2;
  }
  try {
    tt::log::setup("tt_replay", log_level);
    auto config = tt::link::loadLinkConfig(config_dir + "/link.yaml").producer;
    config.node_name = node_name;
    if (!host.empty()) config.host = host;
    if (port > 0) config.port = static_cast<std::uint16_t>(port);

    std::vector<tt::link::TrackSample> track;
    if (generate) {
      tt::replay::ServeTrackOptions serve;
      serve.ball_config_path = config_dir + "/ball.yaml";
      serve.seed = seed;
      track = tt::replay::generateServeTrack(serve);
      std::cout << fmt::format("tt_replay: generated serve (seed {}): {} samples over {:.3f} s\n",
                               seed, track.size(),
                               tt::toSeconds(track.back().observation.capture_time));
    } else {
      track = tt::link::readAnyTrack(track_path);
      std::cout << fmt::format("tt_replay: {} samples from {}\n", track.size(), track_path);
    }
    if (track.empty()) {
      std::cerr << "tt_replay: the track is empty\n";
      return 1;
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::signal(SIGPIPE, SIG_IGN);

    tt::MonotonicClock clock;
    tt::link::Producer producer(config, clock);
    producer.start();
    tt::link::ReplayOptions options;
    options.speed = speed;
    options.as_fast_as_possible = fast;
    options.loops = loop_forever ? 1 << 30 : loops;
    options.print_every = print_every;
    options.wait_ready = tt::fromSeconds(wait_s);
    std::cout << fmt::format("tt_replay: streaming to {}:{} ({})\n", config.host, config.port,
                             fast ? "as fast as possible" : fmt::format("speed x{}", speed));
    const auto result = tt::link::streamTrack(producer, clock, track, options, &std::cout, &g_stop);
    tt::link::waitUntilFlushed(producer, tt::kNanosPerSecond);
    producer.stop();
    const auto s = producer.stats();
    std::cout << fmt::format(
        "tt_replay: sent {} dropped {} in {:.3f} s | sessions {} disconnects {} | pings answered "
        "{} heartbeats {}/{} | {} bytes\n",
        result.sent, result.dropped, result.elapsed_s, s.sessions, s.disconnects, s.pings_answered,
        s.heartbeats_sent, s.heartbeats_received, s.bytes_sent);
    if (!result.connected) {
      const auto why = producer.lastError();
      std::cerr << "tt_replay: no connection to " << config.host << ":" << config.port
                << (why.empty() ? "" : ": " + why) << "\n";
      return 1;
    }
  } catch (const tt::config::ConfigError& e) {
    std::cerr << "tt_replay: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tt_replay: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
