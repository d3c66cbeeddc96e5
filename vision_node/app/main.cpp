// vision_node: stereo capture -> ball detection -> triangulation -> link.
// Default job: the synthetic stereo source fed by generated serves, in real
// time, publishing to the motion_node of config/link.yaml. `--source world
// --truth DIR` renders world_sim's serves instead (the simulated rally). See
// docs/vision.md.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>

#include "tt/capture/frame_source.hpp"
#include "tt/core/cli_checks.hpp"
#include "tt/core/config.hpp"
#include "tt/vision_app/app.hpp"

// Errors of the run are caught below; CLI11 throws before that only for a
// programming error (a duplicate option), which std::terminate reports.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App cli{"vision_node: stereo ball detection and triangulation"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  tt::vision_app::AppOptions o;
  o.config_dir = TT_DEFAULT_CONFIG_DIR;
  o.realtime = true;
  bool no_publish = false;
  cli.add_option("--config-dir", o.config_dir, "folder with cameras.yaml, vision.yaml, ...")
      ->check(CLI::ExistingDirectory);
  cli.add_option("--source", o.source, "frame source")
      ->check(CLI::IsMember({"synthetic", "world", "recorded", "live"}));
  cli.add_option("--truth", o.world_dir,
                 "world: folder with world_sim's serves.csv and truth.csv (world_epoch_ns.txt "
                 "is written there)")
      ->check(CLI::ExistingDirectory);
  cli.add_option("--world-start-delay-s", o.world_start_delay_s,
                 "world, real time: world t = 0 this long after start-up (default 1 s)")
      ->check(CLI::Range(0.0, 600.0))
      ->check(finite);
  cli.add_option("--duration", o.duration_s,
                 "synthetic/world: stop after this much session time (s; default: the last "
                 "serve's end)")
      ->check(CLI::Range(0.001, 1e6))
      ->check(finite);
  cli.add_option("--observations-out", o.observations_out,
                 "write every observation as CSV here at exit (world_t_s with --source world)");
  cli.add_option("--recording", o.recording, "folder of a recorded sequence (--source recorded)");
  cli.add_option("--record", o.record_to, "also write every frame (and synthetic truth) here");
  cli.add_option("--motion-host", o.motion_host, "motion_node address (default: link.yaml)");
  cli.add_option("--motion-port", o.motion_port, "motion_node port (default: link.yaml)")
      ->check(CLI::Range(1, 65535));
  cli.add_flag("--no-publish", no_publish, "do not connect to a motion_node");
  cli.add_option("--serves", o.serves, "synthetic: number of generated serves")
      ->check(CLI::Range(1, 100000));
  // CLI11 reads "-1" into an unsigned seed as 2^64 - 1 and "" as 0.
  cli.add_option("--seed", o.seed, "synthetic: serve and noise seed")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--realtime,!--fast", o.realtime,
               "pace at 125 fps (default) or run as fast as possible (--fast)");
  cli.add_option("--speed-min", o.speed_min, "synthetic: serve speed min (m/s)")
      ->check(CLI::Range(0.5, 40.0))
      ->check(finite);
  cli.add_option("--speed-max", o.speed_max, "synthetic: serve speed max (m/s)")
      ->check(CLI::Range(0.5, 40.0))
      ->check(finite);
  cli.add_option("--noise", o.noise_sigma, "synthetic: sensor noise sigma (8-bit levels)")
      ->check(CLI::Range(0.0, 50.0))
      ->check(finite);
  cli.add_option("--drop", o.drop_probability, "synthetic: per-camera frame drop probability")
      ->check(CLI::Range(0.0, 0.5))
      ->check(finite);
  cli.add_flag("--quiet", o.quiet, "no progress lines");
  CLI11_PARSE(cli, argc, argv);
  o.publish = !no_publish;
  if (o.source == "world" && o.world_dir.empty()) {
    std::cerr << "vision_node: --source world needs --truth DIR (world_sim serve's output)\n";
    return 2;
  }
  if (o.speed_min > 0.0 && o.speed_max > 0.0 && o.speed_min > o.speed_max) {
    std::cerr << "vision_node: --speed-min must not exceed --speed-max\n";
    return 2;
  }
  try {
    const tt::vision_app::RunReport report = tt::vision_app::runVision(o);
    tt::vision_app::printReport(report, std::cout);
    return report.source_error ? 1 : 0;
  } catch (const tt::config::ConfigError& e) {
    std::cerr << "vision_node: configuration error: " << e.what() << "\n";
  } catch (const tt::capture::SourceError& e) {
    std::cerr << "vision_node: source error: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "vision_node: " << e.what() << "\n";
  }
  return 2;
}
