// tt_rally_sim: the fast closed-loop rally (tt::rally::RallySim), serve by
// serve with progress, then world_sim's summary table of issue 7.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>

#include "tt/core/cli_checks.hpp"
#include "tt/rally/rally.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"Closed-loop rally in one process: serves, pipeline, servo, emulated drives"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  tt::rally::RallySettings settings;
  settings.config_dir = TT_CONFIG_DIR;
  int serves = 0;
  int first = 0;
  app.add_option("--config-dir", settings.config_dir, "folder of world.yaml, pipeline.yaml, ...");
  app.add_option("--serves", serves, "serves to play (default: world.yaml's serves)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--first", first, "index of the first serve")->check(CLI::Range(0, 100000));
  // Millimetres and milliseconds on the command line, SI inside; CLI11
  // checks the numbers (a bad one is a usage error, not a crash).
  double noise_mm = settings.observation_noise_m * 1e3;
  double latency_ms = settings.vision_latency_s * 1e3;
  app.add_option("--noise-mm", noise_mm, "observation noise, 1 sigma (mm)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str()
      ->check(finite);
  app.add_option("--latency-ms", latency_ms, "vision latency, capture to pipeline (ms)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str()
      ->check(finite);
  // CLI11 reads "-1" into an unsigned seed as 2^64 - 1 and "" as 0.
  app.add_option("--noise-seed", settings.noise_seed, "seed of the observation noise")
      ->check(CLI::NonNegativeNumber);
  bool map = false;
  app.add_flag("--feasibility-map", map,
               "print where on the stroke plane the configured stroke is feasible, then exit");
  bool verbose = false;
  app.add_flag("--verbose", verbose, "log the pipeline's state transitions");
  CLI11_PARSE(app, argc, argv);
  settings.observation_noise_m = noise_mm * 1e-3;
  settings.vision_latency_s = latency_ms * 1e-3;
  spdlog::set_level(verbose ? spdlog::level::info : spdlog::level::warn);
  try {
    tt::rally::RallySim sim(settings);
    if (serves == 0) serves = sim.world().serve_count;
    if (map) {
      std::printf("%s", tt::rally::feasibilityMap(sim, serves).c_str());
      return 0;
    }
    std::vector<tt::world::ServeOutcome> outcomes;
    for (int i = first; i < first + serves; ++i) {
      const tt::rally::ServeRun run = sim.play(i);
      std::printf("[%3d/%d] %s\n", i - first + 1, serves, tt::rally::describe(run).c_str());
      std::fflush(stdout);
      outcomes.push_back(run.outcome);
    }
    std::printf("\n%s", tt::world::formatSummary(tt::world::summarize(outcomes)).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tt_rally_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

// Run-time errors are handled inside run(); what reaches here is CLI11's
// construction error (a programming error) or std::bad_alloc.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tt_rally_sim: %s\n", e.what());
    return 1;
  }
}
