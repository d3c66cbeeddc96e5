// world_sim: the world of the simulated rally.
//   world_sim serve --config config/world.yaml --out out/rally
//       draws the serves and writes their truth (serves.csv, truth.csv) for
//       the synthetic cameras and for scoring
//   world_sim score --config config/world.yaml --truth out/rally --joints feedback.csv
//       evaluates the racket-ball contact of every serve from the logged drive
//       feedback, prints the rally summary, writes outcomes.csv and PNG plots
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "tt/core/config.hpp"
#include "tt/core/log.hpp"
#include "tt/kinematics/arm_model.hpp"
#include "tt/world/rally_plot.hpp"
#include "tt/world/scoring.hpp"
#include "tt/world/truth_file.hpp"
#include "tt/world/world_config.hpp"

namespace {

namespace fs = std::filesystem;
using namespace tt::world;

int runServe(const WorldConfig& config, const std::string& out_dir) {
  fs::create_directories(out_dir);
  std::vector<PlannedServe> serves;
  serves.reserve(static_cast<std::size_t>(config.serve_count));
  for (int i = 0; i < config.serve_count; ++i) {
    serves.push_back(planServe(config, i));
    if ((i + 1) % 10 == 0 || i + 1 == config.serve_count) {
      spdlog::info("planned {}/{} serves", i + 1, config.serve_count);
    }
  }
  writeServes((fs::path(out_dir) / "serves.csv").string(), serves);
  const auto rows = writeTruth((fs::path(out_dir) / "truth.csv").string(), config.ball.model,
                               serves, config.truth_rate_hz, config.truth_duration_s);
  spdlog::info("wrote {} serves and {} truth samples ({} Hz) to {}", serves.size(), rows,
               config.truth_rate_hz, out_dir);
  return 0;
}

void writeOutcomes(const std::string& path, const std::vector<ServeOutcome>& outcomes) {
  std::ofstream out(path);
  out << "serve,reachable,feedback,hit,contact_t_s,intercept_error_m,return,landing_x,landing_y,"
         "landing_error_m,closest_approach_m\n";
  for (const auto& o : outcomes) {
    const auto& h = o.contact.hit;
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{:.6f}\n", o.serve, int(o.reachable),
                       int(o.has_feedback), int(o.hit()), h ? fmt::format("{:.6f}", h->t) : "",
                       h ? fmt::format("{:.6f}", h->offset) : "",
                       o.ret ? toString(o.ret->result) : "",
                       o.ret ? fmt::format("{:.4f}", o.ret->landing.position.x()) : "",
                       o.ret ? fmt::format("{:.4f}", o.ret->landing.position.y()) : "",
                       o.returned() ? fmt::format("{:.4f}", o.ret->landing_error) : "",
                       o.contact.closest_approach);
  }
}

int runScore(const WorldConfig& config, const std::string& truth_dir,
             const std::string& joints_path, const std::string& out_dir, int plot_serve) {
  const auto arm = tt::kinematics::ArmModel::loadFile(config.robot_config_path);
  const auto serves = readServes((fs::path(truth_dir) / "serves.csv").string());
  const auto joints = readJointLog(joints_path);
  spdlog::info("scoring {} serves against {} joint samples from {}", serves.size(), joints.size(),
               joints_path);
  fs::create_directories(out_dir);

  std::vector<ServeOutcome> outcomes;
  for (const auto& serve : serves) {
    outcomes.push_back(scoreServe(config, arm, serve, joints));
    if ((serve.index + 1) % 10 == 0) {
      spdlog::info("scored {}/{} serves", serve.index + 1, serves.size());
    }
  }
  writeOutcomes((fs::path(out_dir) / "outcomes.csv").string(), outcomes);
  const auto summary = summarize(outcomes);
  const std::string text = formatSummary(summary);
  std::ofstream(fs::path(out_dir) / "summary.txt") << text;
  std::cout << text;

  // Plot the requested serve, or the first one with a contact (else serve 0).
  int chosen = plot_serve;
  if (chosen < 0) {
    chosen = 0;
    for (const auto& o : outcomes) {
      if (o.hit()) {
        chosen = o.serve;
        break;
      }
    }
  }
  if (chosen < static_cast<int>(serves.size())) {
    const auto& serve = serves[static_cast<std::size_t>(chosen)];
    const auto& outcome = outcomes[static_cast<std::size_t>(chosen)];
    RallyPlotData plot;
    plot.serve = chosen;
    plot.target = config.target;
    plot.joints = jointWindow(joints, serve.launch.t, serve.launch.t + config.serve_interval_s);
    plot.racket = racketTrack(arm, plot.joints);
    const double until =
        outcome.contact.hit ? outcome.contact.hit->t - serve.launch.t : config.truth_duration_s;
    plot.ball_truth = sampleFlight(config.ball.model, serve.launch, 0.004, until, false);
    if (outcome.contact.hit) {
      plot.contact = outcome.contact.hit;
      plot.ball_return = sampleFlight(config.ball.model, outcome.contact.hit->ball_out, 0.004,
                                      config.return_flight_limit_s, true);
    }
    for (const auto& png : writeRallyPlots(plot, out_dir, fmt::format("serve_{:03d}", chosen))) {
      spdlog::info("plot {}", png);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"world_sim: serves, truth and scoring of the simulated rally"};
  app.require_subcommand(1);
  std::string config_path = "config/world.yaml";
  std::string log_level = "info";
  app.add_option("--config", config_path, "world config (YAML)")->check(CLI::ExistingFile);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");

  auto* serve = app.add_subcommand("serve", "draw the serves and write their truth");
  std::string out_dir = "out/rally";
  int serve_count = 0;
  serve->add_option("--out", out_dir, "output folder for serves.csv and truth.csv");
  serve->add_option("--serves", serve_count, "number of serves (overrides the config)")
      ->check(CLI::Range(1, 100000));

  auto* score =
      app.add_subcommand("score", "evaluate the contacts from the drive feedback and summarise");
  std::string truth_dir = "out/rally";
  std::string joints_path;
  std::string score_out;
  int plot_serve = -1;
  score->add_option("--truth", truth_dir, "folder written by 'world_sim serve'")
      ->check(CLI::ExistingDirectory);
  score->add_option("--joints", joints_path, "joint feedback log (t_s,q1..q7)")
      ->required()
      ->check(CLI::ExistingFile);
  score->add_option("--out", score_out, "output folder (default: the truth folder)");
  score->add_option("--plot-serve", plot_serve, "serve to plot (default: the first hit)")
      ->check(CLI::NonNegativeNumber);

  CLI11_PARSE(app, argc, argv);
  try {
    tt::log::setup("world_sim", log_level);
    WorldConfig config = loadWorldConfig(config_path);
    if (serve_count > 0) {
      config.serve_count = serve_count;
    }
    if (*serve) {
      return runServe(config, out_dir);
    }
    return runScore(config, truth_dir, joints_path, score_out.empty() ? truth_dir : score_out,
                    plot_serve);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
