// tt_rally_sim: the fast closed-loop rally (tt::rally::RallySim), serve by
// serve with progress, then world_sim's summary table of issue 7. The balls:
// a seeded sample of real rally balls (world.yaml incoming/balls_file, or
// --balls FILE), or the aimed launcher (--launcher, or the fallback when the
// default ball file is absent).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "tt/core/cli_checks.hpp"
#include "tt/rally/feasibility_map.hpp"
#include "tt/rally/rally.hpp"
#include "tt/world/ball_states.hpp"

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
  std::uint64_t seed = 0;
  // CLI11 reads "-1" into an unsigned seed as 2^64 - 1 and "" as 0.
  auto* seed_opt = app.add_option("--seed", seed, "rally seed: which balls (overrides world.seed)")
                       ->check(CLI::NonNegativeNumber);
  std::string balls_path;
  auto* balls_opt = app.add_option("--balls", balls_path,
                                   "ball-state JSON of real rally balls (overrides "
                                   "world.balls_file)")
                        ->check(tt::cli::nonEmpty())
                        ->check(CLI::ExistingFile);
  bool launcher = false;
  app.add_flag("--launcher", launcher, "the aimed launcher of world.yaml's serve: section")
      ->excludes(balls_opt);
  app.add_flag("--same-physics", settings.same_physics,
               "fly the balls with ball.yaml's model, the robot's own, instead of world.yaml's "
               "physics: (the world before issue 12)");
  bool map = false;
  app.add_flag("--feasibility-map", map,
               "map where on the stroke region each pattern is feasible (text and a PNG heat "
               "map), then exit");
  std::string map_pattern;
  app.add_option("--pattern", map_pattern, "with --feasibility-map: map this pattern only")
      ->check(CLI::IsMember({"push_block", "chop", "loop", "drive", "smash"}));
  std::string map_png = "out/feasibility_map.png";
  app.add_option("--map-png", map_png, "with --feasibility-map: the heat map's PNG path")
      ->capture_default_str()
      ->check(tt::cli::nonEmpty());
  bool oracle = false;
  app.add_flag("--oracle", oracle,
               "for each ball, what the planner could play with a perfect prediction, then exit");
  double reaction_s = 0.25;
  app.add_option("--oracle-reaction-s", reaction_s,
                 "with --oracle: the arm starts moving this long after each ball's launch (s)")
      ->check(CLI::Range(0.0, 2.0))
      ->check(finite)
      ->capture_default_str();
  bool ready_search = false;
  app.add_flag("--ready-search", ready_search,
               "rank candidate ready postures by the balls the oracle finds feasible from rest "
               "at each alone (uses --oracle-reaction-s), then exit");
  bool fresh_estimator = false;
  app.add_flag("--fresh-estimator", fresh_estimator,
               "every serve starts from ball.yaml's model; by default the estimator carries what "
               "its online estimation learned from serve to serve, as a motion node's does");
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
      tt::rally::FeasibilityMapSettings ms;
      if (!map_pattern.empty()) ms.pattern = tt::strike::patternFromString(map_pattern);
      ms.incoming_velocity = tt::rally::meanIncomingVelocity(sim, serves);
      const tt::rally::FeasibilityMap fm =
          tt::rally::computeFeasibilityMap(sim, ms, [](int done, int total) {
            std::fprintf(stderr, "\rfeasibility map: row %d of %d", done, total);
            if (done == total) std::fprintf(stderr, "\n");
          });
      std::printf("incoming ball velocity (%.2f, %.2f, %.2f) m/s, the mean of %d balls\n",
                  ms.incoming_velocity.x(), ms.incoming_velocity.y(), ms.incoming_velocity.z(),
                  serves);
      std::printf("%s", tt::rally::formatFeasibilityMap(fm).c_str());
      const auto parent = std::filesystem::path(map_png).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent);
      tt::rally::writeFeasibilityPng(fm, map_png);
      std::printf("heat map: %s\n", map_png.c_str());
      return 0;
    }
    tt::world::WorldConfig world = sim.world();
    if (seed_opt->count() > 0) world.seed = seed;
    tt::world::IncomingOptions options;
    if (launcher) world.incoming = tt::world::IncomingSource::kLauncher;
    if (!balls_path.empty()) {
      world.incoming = tt::world::IncomingSource::kRallyBalls;
      world.balls_file = balls_path;
      options.fallback_when_missing = false;  // the user named it
    }
    const tt::world::IncomingPlan plan = tt::world::planIncoming(world, first + serves, options);
    if (!plan.stats.warning.empty()) {
      std::fprintf(stderr, "tt_rally_sim: warning: %s\n", plan.stats.warning.c_str());
    }
    if (ready_search) {
      std::vector<tt::world::PlannedServe> balls(plan.serves.begin() + first, plan.serves.end());
      tt::rally::ReadySearchSettings rs;
      rs.reaction_s = reaction_s;
      // In front of the shoulder (x 1.5, y 0.1, z 0.63 m) from the backhand
      // side to the forehand side, low to high over the table.
      for (const double x : {1.25, 1.35, 1.45}) {
        for (double y = -0.35; y < 0.56; y += 0.15) {
          for (const double z : {0.10, 0.25, 0.40}) rs.racket_positions.emplace_back(x, y, z);
        }
      }
      const auto ranked = tt::rally::searchReadyPostures(sim, balls, rs, [](int done, int total) {
        std::fprintf(stderr, "\rready search: candidate %d of %d", done, total);
        if (done == total) std::fprintf(stderr, "\n");
      });
      std::printf("%s",
                  tt::rally::formatReadySearch(ranked, static_cast<int>(balls.size()), 15).c_str());
      return 0;
    }
    if (oracle) {
      std::vector<tt::world::PlannedServe> balls(plan.serves.begin() + first, plan.serves.end());
      std::printf("%s", tt::rally::oracleReport(sim, balls, reaction_s).c_str());
      return 0;
    }
    std::vector<tt::world::ServeOutcome> outcomes;
    tt::estimation::LearnedBallModel learned;
    for (std::size_t i = static_cast<std::size_t>(first); i < plan.serves.size(); ++i) {
      const tt::rally::ServeRun run = sim.play(plan.serves[i], learned);
      if (!fresh_estimator || i + 1 == plan.serves.size()) learned = run.learned;
      std::printf("[%3zu/%d] %s\n", i - static_cast<std::size_t>(first) + 1, serves,
                  tt::rally::describe(run).c_str());
      std::fflush(stdout);
      outcomes.push_back(run.outcome);
    }
    const tt::world::RallySummary summary = tt::world::summarize(outcomes);
    std::printf("\n%s", tt::world::formatSummary(summary).c_str());
    // Skips and the drawn count are of the whole sample (serves 0..first+serves).
    std::printf("%s", tt::world::formatIncoming(plan.stats, summary.reachable).c_str());
    const tt::ball::TableBounceModel& law = learned.bounce;
    std::printf(
        "estimator %s: drag k_D %.4f 1/m (%d flights), table bounce k (%.3f, %.3f, %.3f), "
        "restitution %.3f (%d bounces)\n",
        fresh_estimator ? "(fresh each serve) at the last serve" : "learned over the rally",
        learned.drag_kd, learned.drags_learned, law.linear.k.x(), law.linear.k.y(),
        law.linear.k.z(), law.spin.restitution, learned.bounces_learned);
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
