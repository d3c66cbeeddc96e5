// sim/synthetic_stereo's world paths: world_sim's truth files become the
// paths the synthetic cameras draw, on the world clock, equal to the truth
// and with exact bounces; bad or inconsistent files are errors naming file
// and line.
#include "tt/synthetic_stereo/world_paths.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "world_truth_fixture.hpp"

namespace tt::synthetic_stereo {
namespace {

using tt::testing::readLines;
using tt::testing::writeLines;
using tt::testing::writeWorldTruth;

std::string errorOf(const std::string& dir, const ball::BallModel& model) {
  try {
    (void)loadWorldServePaths(dir, model);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(WorldPathsTest, PathsFollowTheTruthOnTheWorldClock) {
  const auto w = writeWorldTruth("paths_follow", 3);
  const WorldServePaths paths = loadWorldServePaths(w.dir.string(), w.config.ball.model);
  ASSERT_EQ(paths.serves.size(), 3U);
  ASSERT_EQ(paths.paths.size(), 3U);
  const auto truth = world::readTruth((w.dir / "truth.csv").string());
  // truth.csv is written to 1 um; the re-simulation agrees to that.
  EXPECT_LT(paths.max_truth_deviation_m, 2e-6);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(paths.serves[i].index, static_cast<int>(i));
    EXPECT_DOUBLE_EQ(paths.serves[i].launch_s, w.serves[i].launch.t);
    EXPECT_DOUBLE_EQ(paths.paths[i].start_s, w.serves[i].launch.t);
    // truth.csv stops at the truth duration or when the ball reaches the floor.
    double last = 0.0;
    for (const auto& s : truth) {
      if (s.serve == static_cast<int>(i)) {
        last = s.sample.state.t;
      }
    }
    EXPECT_DOUBLE_EQ(paths.serves[i].truth_end_s, last);
    EXPECT_LE(last, w.serves[i].launch.t + w.config.truth_duration_s + 1e-9);
  }
  EXPECT_DOUBLE_EQ(paths.end_s, paths.serves.back().truth_end_s);
  // Every truth sample inside a drawn path is where the path draws the ball
  // (the path's time axis is the world clock).
  std::size_t compared = 0;
  for (const auto& s : truth) {
    const ScheduledPath& p = paths.paths[static_cast<std::size_t>(s.serve)];
    Eigen::Vector3d at;
    if (p.path.positionAt(s.sample.state.t, at)) {
      EXPECT_LT((at - s.sample.state.position).norm(), 2e-6) << "t " << s.sample.state.t;
      ++compared;
    }
  }
  EXPECT_GT(compared, 3U * 500U);
}

TEST(WorldPathsTest, TwentyServesOfTheMainJobAllLoad) {
  // config/world.yaml as the main job runs it (its first 20 serves, 3 s apart); some
  // truth ends at the floor before the 1.2 s, which must match too.
  const auto w = writeWorldTruth("twenty", 20, 3.0);
  const WorldServePaths paths = loadWorldServePaths(w.dir.string(), w.config.ball.model);
  EXPECT_EQ(paths.serves.size(), 20U);
  EXPECT_EQ(paths.paths.size(), 20U);
  EXPECT_LT(paths.max_truth_deviation_m, 2e-6);
  for (std::size_t i = 0; i < paths.serves.size(); ++i) {
    EXPECT_GT(paths.serves[i].drawn_end_s - paths.serves[i].launch_s, 0.5) << "serve " << i;
  }
}

TEST(WorldPathsTest, BounceIsAnExactCornerAndTheDrawnPathEndsAtTheRobot) {
  const auto w = writeWorldTruth("bounce", 2);
  const WorldServePaths paths = loadWorldServePaths(w.dir.string(), w.config.ball.model);
  const double radius = w.config.ball.model.table.ball_radius;
  for (const ScheduledPath& p : paths.paths) {
    // The lowest drawn point over the table is the contact itself (centre one
    // radius above the surface), not a chord between two samples above it.
    double lowest = 1e9;
    for (const PathSample& s : p.path.samples()) {
      if (std::abs(s.position.x()) < 1.37) {
        lowest = std::min(lowest, s.position.z());
      }
    }
    EXPECT_NEAR(lowest, radius, 1e-6);
    const PathSample& last = p.path.samples().back();
    EXPECT_LE(last.position.x(), WorldPathSettings{}.end_x);
    EXPECT_GE(last.position.z(), WorldPathSettings{}.min_z);
    // It passed the stroke plane before it stops being drawn.
    EXPECT_GT(last.position.x(), 1.25);
  }
}

TEST(WorldPathsTest, TruthFromAnotherBallModelIsRejectedWithTheLine) {
  const auto w = writeWorldTruth("other_model", 1);
  ball::BallModel other = w.config.ball.model;
  other.flight.drag_kd *= 1.2;
  const std::string error = errorOf(w.dir.string(), other);
  EXPECT_NE(error.find("truth.csv:"), std::string::npos) << error;
  EXPECT_NE(error.find("another ball.yaml"), std::string::npos) << error;
}

TEST(WorldPathsTest, EditedTruthSampleIsRejectedWithItsLine) {
  const auto w = writeWorldTruth("edited", 1);
  auto lines = readLines(w.dir / "truth.csv");
  ASSERT_GT(lines.size(), 300U);
  // Line 300: move the ball 1 mm up (z is the 5th field).
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(lines[299]);
  while (std::getline(in, field, ',')) {
    fields.push_back(field);
  }
  fields[4] = std::to_string(std::stod(fields[4]) + 0.001);
  std::string edited;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    edited += (i > 0 ? "," : "") + fields[i];
  }
  lines[299] = edited;
  writeLines(w.dir / "truth.csv", lines);
  const std::string error = errorOf(w.dir.string(), w.config.ball.model);
  EXPECT_NE(error.find("truth.csv:300:"), std::string::npos) << error;
}

TEST(WorldPathsTest, MissingAndMalformedFilesNameFileAndLine) {
  const auto w = writeWorldTruth("malformed", 2);
  const ball::BallModel& model = w.config.ball.model;

  std::filesystem::remove(w.dir / "truth.csv");
  std::string error = errorOf(w.dir.string(), model);
  EXPECT_NE(error.find("truth.csv"), std::string::npos) << error;

  const auto w2 = writeWorldTruth("malformed2", 2);
  auto lines = readLines(w2.dir / "truth.csv");
  lines[4] = "0,0.003,1.0,abc,0.2,1,1,1,0,0,0,0";
  writeLines(w2.dir / "truth.csv", lines);
  error = errorOf(w2.dir.string(), model);
  EXPECT_NE(error.find("truth.csv:5:"), std::string::npos) << error;

  const auto w3 = writeWorldTruth("malformed3", 2);
  lines = readLines(w3.dir / "serves.csv");
  lines[2] = lines[2].substr(0, lines[2].rfind(','));
  writeLines(w3.dir / "serves.csv", lines);
  error = errorOf(w3.dir.string(), model);
  EXPECT_NE(error.find("serves.csv:3:"), std::string::npos) << error;

  const auto w4 = writeWorldTruth("malformed4", 2);
  std::filesystem::remove(w4.dir / "serves.csv");
  error = errorOf(w4.dir.string(), model);
  EXPECT_NE(error.find("serves.csv"), std::string::npos) << error;

  const auto w5 = writeWorldTruth("malformed5", 2);
  writeLines(w5.dir / "serves.csv", {readLines(w5.dir / "serves.csv")[0]});
  error = errorOf(w5.dir.string(), model);
  EXPECT_NE(error.find("serves.csv: no serves"), std::string::npos) << error;
}

TEST(WorldPathsTest, InconsistentFilesAreRejected) {
  const ball::BallModel model =
      world::loadWorldConfig(std::string(TT_CONFIG_DIR) + "/world.yaml").ball.model;
  // A truth row of a serve serves.csv does not have.
  const auto w = writeWorldTruth("unknown_serve", 1);
  auto lines = readLines(w.dir / "truth.csv");
  lines.push_back("7" + lines.back().substr(lines.back().find(',')));
  writeLines(w.dir / "truth.csv", lines);
  std::string error = errorOf(w.dir.string(), model);
  EXPECT_NE(error.find(":" + std::to_string(lines.size()) + ": serve 7 is not in"),
            std::string::npos)
      << error;

  // Time going back within a serve.
  const auto w2 = writeWorldTruth("time_back", 1);
  lines = readLines(w2.dir / "truth.csv");
  std::swap(lines[10], lines[11]);
  writeLines(w2.dir / "truth.csv", lines);
  error = errorOf(w2.dir.string(), model);
  EXPECT_NE(error.find("truth.csv:12:"), std::string::npos) << error;

  // A serve without truth.
  const auto w3 = writeWorldTruth("no_truth", 2);
  lines = readLines(w3.dir / "truth.csv");
  std::vector<std::string> first_only{lines[0]};
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].rfind("0,", 0) == 0) {
      first_only.push_back(lines[i]);
    }
  }
  writeLines(w3.dir / "truth.csv", first_only);
  error = errorOf(w3.dir.string(), model);
  EXPECT_NE(error.find("no samples of serve 1"), std::string::npos) << error;

  // Serves whose truth windows overlap (launch every 0.5 s, 1.2 s of truth).
  const auto w4 = writeWorldTruth("overlap", 2, 0.5);
  error = errorOf(w4.dir.string(), model);
  EXPECT_NE(error.find("serves.csv:3: serve 1 launches at 0.5 s, before serve 0's truth ends"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace tt::synthetic_stereo
