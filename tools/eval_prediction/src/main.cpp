// tt_eval_prediction: fits the ball model on the fit split of recorded
// flights, then feeds every held-out flight observation by observation to the
// estimator and reports the error of the predicted plane crossing against the
// lead time, beside the naive reference in the same run (with the ratio), and
// plots error against lead time (PNG via gnuplot).
//
//   tt_eval_prediction --data ../shared/data/mpi_ball_trajectories --plot eval.png
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>

#include "tt/ball/config.hpp"
#include "tt/ball_fit/dataset.hpp"
#include "tt/ball_fit/evaluation.hpp"
#include "tt/ball_fit/fit.hpp"
#include "tt/core/cli_checks.hpp"

namespace {

using tt::ball_fit::EvalRow;

void printTable(const std::vector<EvalRow>& ours, const std::vector<EvalRow>& naive) {
  std::printf(
      "\n| lead ms | class | n | median mm | p90 mm | median dt ms | naive median mm | "
      "naive p90 mm | naive dt ms | ratio naive/ours (median) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : ours) {
    const EvalRow* n = tt::ball_fit::findRow(naive, r.lead_s, r.spin_class);
    if (r.stats.count == 0 && (n == nullptr || n->stats.count == 0)) {
      continue;
    }
    std::printf(
        "| %.0f | %s | %zu%s | %.1f | %.1f | %.2f | %.1f | %.1f | %.2f | %.2f |\n", r.lead_s * 1e3,
        r.spin_class.c_str(), r.stats.count,
        r.stats.failures ? (" (+" + std::to_string(r.stats.failures) + " no pred)").c_str() : "",
        r.stats.median_pos * 1e3, r.stats.p90_pos * 1e3, r.stats.median_time * 1e3,
        n ? n->stats.median_pos * 1e3 : 0.0, n ? n->stats.p90_pos * 1e3 : 0.0,
        n ? n->stats.median_time * 1e3 : 0.0, n ? n->stats.median_pos / r.stats.median_pos : 0.0);
  }
}

void plot(const std::string& png, const std::vector<EvalRow>& ours,
          const std::vector<EvalRow>& naive) {
  const std::string dat = png + ".dat";
  {
    std::ofstream out(dat);
    out << "# lead_ms ours_median_mm ours_p90_mm naive_median_mm naive_p90_mm\n";
    for (const auto& r : ours) {
      if (r.spin_class != "all") {
        continue;
      }
      const EvalRow* n = tt::ball_fit::findRow(naive, r.lead_s, "all");
      out << r.lead_s * 1e3 << ' ' << r.stats.median_pos * 1e3 << ' ' << r.stats.p90_pos * 1e3
          << ' ' << (n ? n->stats.median_pos * 1e3 : 0) << ' ' << (n ? n->stats.p90_pos * 1e3 : 0)
          << '\n';
    }
  }
  const std::string script = png + ".gp";
  {
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 900,600\nset output '" << png << "'\n"
       << "set title 'Plane-crossing prediction error vs lead time (held-out MPI flights)'\n"
       << "set xlabel 'lead time before the crossing (ms)'\nset ylabel 'position error (mm)'\n"
       << "set grid\nset key top left\n"
       << "plot '" << dat << "' using 1:2 with linespoints lw 2 title 'estimator median', \\\n"
       << "     '" << dat << "' using 1:3 with linespoints dt 2 title 'estimator p90', \\\n"
       << "     '" << dat << "' using 1:4 with linespoints lw 2 title 'naive median', \\\n"
       << "     '" << dat << "' using 1:5 with linespoints dt 2 title 'naive p90'\n";
  }
  const std::string cmd = "gnuplot '" + script + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "gnuplot failed (is gnuplot installed?)\n");
  } else {
    std::printf("wrote %s\n", png.c_str());
  }
}

int run(int argc, char** argv) {
  CLI::App app{"Prediction error vs lead time on recorded flights, with the naive reference"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::string data_dir = std::string(TT_SHARED_DATA_DIR) + "/mpi_ball_trajectories";
  std::string config = std::string(TT_CONFIG_DIR) + "/ball.yaml";
  std::string bounce = "linear";
  std::string split = "held-out";
  std::string png;
  bool spin = true;
  bool magnus = true;
  bool spin_gain = true;
  double bounce_sigma = -1.0;
  double bounce_height_sigma = -1.0;
  bool config_settings = false;
  double sigma = 0.0;
  double accel_noise = -1.0;
  app.add_option("--data", data_dir, "MPI data folder")->check(CLI::ExistingDirectory);
  app.add_option("--config", config, "ball config (estimator settings, start values)")
      ->check(CLI::ExistingFile);
  app.add_option("--bounce", bounce, "bounce model to fit")
      ->check(CLI::IsMember({"linear", "spin"}));
  app.add_flag("--spin,!--no-spin", spin,
               "fit a spin per flight with the Magnus term (default) and let the estimator "
               "estimate spin");
  app.add_flag("--magnus,!--no-magnus", magnus,
               "with spin, also fit the Magnus coefficient k_m (default)");
  app.add_flag("--spin-gain,!--no-spin-gain", spin_gain,
               "with spin and the linear bounce, also fit the spin the bounce gives (default)");
  app.add_option("--split", split, "flights to evaluate")
      ->check(CLI::IsMember({"held-out", "fit", "all"}));
  app.add_flag("--config-settings", config_settings,
               "run the estimator with the config's settings as they are (the simulator's) "
               "instead of the real-flight settings");
  app.add_option("--sigma", sigma, "override the estimator's measurement sigma (m)")
      ->check(finite)
      ->check(CLI::PositiveNumber);
  app.add_option("--accel-noise", accel_noise, "override the estimator's process noise")
      ->check(finite)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bounce-sigma", bounce_sigma,
                 "override the estimator's bounce_velocity_sigma (m/s)")
      ->check(finite)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bounce-height-sigma", bounce_height_sigma,
                 "override the estimator's bounce_height_sigma_m (m)")
      ->check(finite)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--plot", png, "write a PNG of error vs lead time here");
  CLI11_PARSE(app, argc, argv);
  try {
    tt::ball::BallConfig cfg = tt::ball::loadBallConfig(config);
    if (!config_settings) {
      cfg.estimator = tt::ball_fit::realFlightSettings(cfg.estimator);
    }
    if (sigma > 0.0) {
      cfg.estimator.measurement_sigma_m = sigma;
    }
    if (accel_noise >= 0.0) {
      cfg.estimator.accel_noise = accel_noise;
    }
    if (bounce_sigma >= 0.0) {
      cfg.estimator.bounce_velocity_sigma = bounce_sigma;
    }
    if (bounce_height_sigma >= 0.0) {
      cfg.estimator.bounce_height_sigma_m = bounce_height_sigma;
    }
    const auto flights = tt::ball_fit::loadMpiDataset(data_dir);
    std::vector<const tt::ball_fit::Flight*> fit_set;
    std::vector<tt::ball_fit::EvalCase> cases;
    std::size_t skipped = 0;
    for (const auto& f : flights) {
      if (!tt::ball_fit::isHeldOut(f)) {
        fit_set.push_back(&f);
      }
      // "fit" evaluates the fitted flights themselves: for choosing estimator
      // settings without looking at the held-out flights.
      const bool evaluated = split == "all" || (split == "fit") != tt::ball_fit::isHeldOut(f);
      if (evaluated) {
        tt::ball_fit::EvalCase c;
        if (tt::ball_fit::makeEvalCase(f, c)) {
          cases.push_back(c);
        } else {
          ++skipped;
        }
      }
    }
    std::printf("fitting the model on %zu flights (even indices)...\n", fit_set.size());
    std::printf(
        "estimator: sigma %.4f m, accel noise %.3f, bounce sigma %.3f m/s, bounce height sigma "
        "%.4f m\n",
        cfg.estimator.measurement_sigma_m, cfg.estimator.accel_noise,
        cfg.estimator.bounce_velocity_sigma, cfg.estimator.bounce_height_sigma_m);
    tt::ball::BallModel start = cfg.model;
    start.bounce.kind =
        bounce == "spin" ? tt::ball::BounceKind::kSpin : tt::ball::BounceKind::kLinear;
    tt::ball_fit::FitOptions opt;
    opt.fit_spin = spin;
    opt.fit_magnus = spin && magnus;
    opt.fit_spin_gain = spin && spin_gain;
    const auto fit =
        tt::ball_fit::fitFlights(fit_set, start, tt::ball_fit::LabFrame{}, opt,
                                 [](int it, double rms, const tt::ball_fit::FitReport&) {
                                   std::printf("  fit iteration %2d: rms %.2f mm\n", it, rms * 1e3);
                                   std::fflush(stdout);
                                 });
    const auto& k = fit.model.bounce.linear.k;
    const auto& b = fit.model.bounce.linear.b;
    std::printf(
        "fitted: kd %.4f km %.5f K (%.3f %.3f %.3f) b (%.3f %.3f %.3f) e %.3f mu %.3f "
        "offset %.3f spin gain %.3f lab table z %.4f\n",
        fit.model.flight.drag_kd, fit.model.flight.magnus_km, k.x(), k.y(), k.z(), b.x(), b.y(),
        b.z(), fit.model.bounce.spin.restitution, fit.model.bounce.spin.friction,
        fit.model.bounce.spin.normal_offset, fit.model.bounce.linear.spin_gain, fit.frame.table_z);
    std::printf("evaluating %zu flights (%s; %zu skipped without post-bounce samples)\n",
                cases.size(), split.c_str(), skipped);
    tt::ball::BallModel model = fit.model;
    if (!spin) {
      model.flight.magnus_km = 0.0;
    }
    const auto ours = tt::ball_fit::estimatorPredictor(model, cfg.estimator, fit.frame);
    const auto naive = tt::ball_fit::naivePredictor(fit.frame);
    const std::vector<double> leads{0.3, 0.2, 0.1};
    const auto rows_ours = tt::ball_fit::evaluate(cases, leads, ours);
    const auto rows_naive = tt::ball_fit::evaluate(cases, leads, naive);
    printTable(rows_ours, rows_naive);
    if (!png.empty()) {
      std::vector<double> sweep;
      for (int ms = 40; ms <= 400; ms += 20) {
        sweep.push_back(ms * 1e-3);
      }
      std::printf("\nsweeping %zu lead times for the plot...\n", sweep.size());
      plot(png, tt::ball_fit::evaluate(cases, sweep, ours),
           tt::ball_fit::evaluate(cases, sweep, naive));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tt_eval_prediction: %s\n", e.what());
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
    std::fprintf(stderr, "tt_eval_prediction: %s\n", e.what());
    return 1;
  }
}
