// Prediction accuracy on the real MPI-IS flights (skipped without the data):
// fit on the even-indexed flights, evaluate the held-out odd ones, assert
// issue 4's goals themselves (docs/benchmarks/ball.md says they are met).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tt/ball/config.hpp"
#include "tt/ball_fit/dataset.hpp"
#include "tt/ball_fit/evaluation.hpp"
#include "tt/ball_fit/fit.hpp"
#include "tt/ball_fit/fitted_model.hpp"
#include "tt/ball_fit/mpi_reference.hpp"
#include "tt/ball_fit/nees.hpp"

namespace tf = tt::ball_fit;

namespace {

const std::string kDataDir = std::string(TT_SHARED_DATA_DIR) + "/mpi_ball_trajectories";

bool haveData() {
  return std::filesystem::exists(kDataDir + "/no_spin_robot_simple.csv");
}

// The shipped ball.yaml with the fit tools' default --bounce linear (the
// shipped law is the spin law; these fits and their goals are the linear one's).
tt::ball::BallConfig fitStartConfig() {
  auto cfg = tt::ball::loadBallConfig(std::string(TT_CONFIG_DIR) + "/ball.yaml");
  cfg.model.bounce.kind = tt::ball::BounceKind::kLinear;
  return cfg;
}

}  // namespace

TEST(RealData, ModelFitResidualsAreSmall) {
  if (!haveData()) {
    GTEST_SKIP() << "real ball data not found at " << kDataDir;
  }
  const auto cfg = fitStartConfig();
  const auto flights = tf::loadMpiDataset(kDataDir);
  ASSERT_EQ(flights.size(), 88U);
  std::vector<const tf::Flight*> fit_set;
  for (const auto& f : flights) {
    if (!tf::isHeldOut(f)) {
      fit_set.push_back(&f);
    }
  }
  tf::FitOptions opt;
  opt.fit_spin = true;
  const auto rep = tf::fitFlights(fit_set, cfg.model, tf::LabFrame{}, opt);
  // Tracker noise is 1-3 mm; the model explains the flights to about 1 cm.
  EXPECT_LT(rep.rms, 0.012);
  EXPECT_GT(rep.model.flight.drag_kd, 0.08);
  EXPECT_LT(rep.model.flight.drag_kd, 0.16);
  EXPECT_NEAR(rep.frame.table_z, 0.74, 0.02);
  // Restitution-like factor of the linear bounce.
  EXPECT_LT(rep.model.bounce.linear.k.z(), -0.6);
  EXPECT_GT(rep.model.bounce.linear.k.z(), -1.0);
}

TEST(RealData, HeldOutPredictionMeetsTheGoals) {
  if (!haveData()) {
    GTEST_SKIP() << "real ball data not found at " << kDataDir;
  }
  const auto cfg = fitStartConfig();
  const auto flights = tf::loadMpiDataset(kDataDir);
  std::vector<const tf::Flight*> fit_set;
  std::vector<tf::EvalCase> cases;
  for (const auto& f : flights) {
    if (!tf::isHeldOut(f)) {
      fit_set.push_back(&f);
    } else if (tf::EvalCase c; tf::makeEvalCase(f, c)) {
      cases.push_back(c);
    }
  }
  ASSERT_GE(cases.size(), 30U);
  // The evaluation tool's defaults: spin per flight, k_m and the bounce's spin gain fitted.
  tf::FitOptions opt;
  opt.fit_spin = true;
  opt.fit_magnus = true;
  opt.fit_spin_gain = true;
  const auto fit = tf::fitFlights(fit_set, cfg.model, tf::LabFrame{}, opt);
  // Real balls leave the table with forward roll.
  EXPECT_GT(fit.model.bounce.linear.spin_gain, 0.3);
  const auto rows = tf::evaluate(
      cases, {0.2, 0.1},
      tf::estimatorPredictor(fit.model, tf::realFlightSettings(cfg.estimator), fit.frame));
  const auto naive = tf::evaluate(cases, {0.2, 0.1}, tf::naivePredictor(fit.frame));
  const auto* r200 = tf::findRow(rows, 0.2, "all");
  const auto* r100 = tf::findRow(rows, 0.1, "all");
  const auto* n200 = tf::findRow(naive, 0.2, "all");
  ASSERT_NE(r200, nullptr);
  ASSERT_NE(r100, nullptr);
  ASSERT_NE(n200, nullptr);
  EXPECT_GE(r200->stats.count, 30U);
  EXPECT_LE(r200->stats.failures, 1U);
  EXPECT_LE(r100->stats.failures, 1U);
  // Goals (issue 4): 200 ms median <= 10 mm, p90 <= 25 mm; 100 ms median
  // <= 5 mm; median time error <= 2 ms. Asserted at the goals: the fit and
  // the evaluation are deterministic (fixed data, no seeds, no real time), so
  // no margin is needed; docs/benchmarks/ball.md has 6.2 / 18.9 / 2.4 mm and
  // 1.34 / 0.69 ms.
  EXPECT_LE(r200->stats.median_pos, 0.010);
  EXPECT_LE(r200->stats.p90_pos, 0.025);
  EXPECT_LE(r100->stats.median_pos, 0.005);
  EXPECT_LE(r200->stats.median_time, 0.002);
  EXPECT_LE(r100->stats.median_time, 0.002);
  // And better than the naive reference in the same run.
  EXPECT_LT(r200->stats.median_pos, n200->stats.median_pos);
}

// Issue 12: the model fitted on the fit split, written and read back as
// tt_eval_prediction --model-from does, predicts the held-out flights exactly
// as the fit itself; at 200 ms lead it is at least 2x better than the
// MPI-formulation reference; at least 90 % of the estimator's updates lie
// inside the 95 % chi-square bound.
TEST(RealData, ModelFromFileMatchesTheFitAndBeatsTheMpiFormulation) {
  if (!haveData()) {
    GTEST_SKIP() << "real ball data not found at " << kDataDir;
  }
  const auto cfg = fitStartConfig();
  const auto flights = tf::loadMpiDataset(kDataDir);
  std::vector<const tf::Flight*> fit_set;
  std::vector<const tf::Flight*> held_out;
  std::vector<tf::EvalCase> cases;
  for (const auto& f : flights) {
    if (!tf::isHeldOut(f)) {
      fit_set.push_back(&f);
      continue;
    }
    held_out.push_back(&f);
    if (tf::EvalCase c; tf::makeEvalCase(f, c)) {
      cases.push_back(c);
    }
  }
  tf::FitOptions opt;
  opt.fit_spin = true;
  opt.fit_magnus = true;
  opt.fit_spin_gain = true;
  const auto fit = tf::fitFlights(fit_set, cfg.model, tf::LabFrame{}, opt);
  const std::string path =
      (std::filesystem::temp_directory_path() / "tt_real_data_fit.yaml").string();
  std::ofstream(path) << tf::fittedModelYaml(fit, fit_set.size());
  const auto loaded = tf::loadFittedModel(path, cfg.model);
  std::filesystem::remove(path);
  tf::LabFrame frame = tf::LabFrame{};
  frame.table_z = loaded.lab_table_z;
  const auto settings = tf::realFlightSettings(cfg.estimator);
  const auto direct =
      tf::evaluate(cases, {0.2}, tf::estimatorPredictor(fit.model, settings, fit.frame));
  const auto from_file =
      tf::evaluate(cases, {0.2}, tf::estimatorPredictor(loaded.model, settings, frame));
  const auto peer = tf::evaluate(
      cases, {0.2},
      tf::mpi_reference::predictor(frame, settings.measurement_sigma_m,
                                   settings.init_velocity_sigma, settings.init_spin_sigma));
  const auto* d = tf::findRow(direct, 0.2, "all");
  const auto* m = tf::findRow(from_file, 0.2, "all");
  const auto* p = tf::findRow(peer, 0.2, "all");
  ASSERT_NE(d, nullptr);
  ASSERT_NE(m, nullptr);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(m->stats.count, d->stats.count);
  EXPECT_NEAR(m->stats.median_pos, d->stats.median_pos, 1e-5);
  EXPECT_NEAR(m->stats.p90_pos, d->stats.p90_pos, 1e-5);
  EXPECT_EQ(p->stats.count, d->stats.count);
  EXPECT_GE(p->stats.median_pos, 2.0 * m->stats.median_pos);
  const auto nees = tf::estimatorNees(held_out, loaded.model, settings, frame);
  EXPECT_GT(nees.position.updates, 3000U);
  EXPECT_GE(nees.position.share(), 0.9);
  EXPECT_GE(nees.position_velocity.share(), 0.9);
}
