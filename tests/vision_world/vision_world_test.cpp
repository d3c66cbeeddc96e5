// vision_node on world_sim's serves (--source world): the synthetic cameras
// render the truth of serves.csv/truth.csv on the world clock, through the
// same capture -> detection -> triangulation path as every source. Checked
// against truth.csv itself (not the source's own record): observations lie
// on the true ball at the world time their capture stamp maps to through
// world_epoch_ns.txt, there are none between serves, the session ends with
// the last serve's truth, and bad files are clear errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "tt/vision_app/app.hpp"
#include "tt/vision_app/world_epoch.hpp"
#include "world_truth_fixture.hpp"

namespace tt::vision_app {
namespace {

namespace fs = std::filesystem;
using tt::testing::readLines;
using tt::testing::writeLines;
using tt::testing::writeWorldTruth;

AppOptions worldOptions(const fs::path& dir) {
  AppOptions o;
  o.config_dir = TT_CONFIG_DIR;
  o.source = "world";
  o.world_dir = dir.string();
  o.realtime = false;
  o.publish = false;
  o.quiet = true;
  o.keep_observations = true;
  return o;
}

// truth.csv per serve, linearly interpolated (1 kHz: within 1 mm even at the
// bounce, well inside the tolerance below).
class TruthTable {
 public:
  explicit TruthTable(const std::string& path) {
    for (const auto& s : world::readTruth(path)) {
      by_serve_[s.serve].push_back(s.sample.state);
    }
  }
  /// The serve in play at world time t, and where the ball is.
  bool at(double t, int& serve, Eigen::Vector3d& p) const {
    for (const auto& [index, samples] : by_serve_) {
      if (t < samples.front().t || t > samples.back().t) {
        continue;
      }
      const auto upper =
          std::upper_bound(samples.begin(), samples.end(), t,
                           [](double v, const ball::BallState& s) { return v < s.t; });
      const auto& b = upper == samples.end() ? samples.back() : *upper;
      const auto& a = upper == samples.end() ? samples.back() : *(upper - 1);
      const double w = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
      p = (1.0 - w) * a.position + w * b.position;
      serve = index;
      return true;
    }
    return false;
  }
  [[nodiscard]] double end() const { return by_serve_.rbegin()->second.back().t; }
  [[nodiscard]] std::size_t serves() const { return by_serve_.size(); }

 private:
  std::map<int, std::vector<ball::BallState>> by_serve_;
};

TEST(VisionWorldTest, ObservationsLieOnTheTrueBallAtTheirWorldTime) {
  const auto w = writeWorldTruth("two_serves", 2);
  const fs::path epoch_file = w.dir / kWorldEpochFileName;
  const RunReport r = runVision(worldOptions(w.dir));
  ASSERT_FALSE(r.source_error) << r.error;
  ASSERT_TRUE(r.world_epoch.has_value());
  EXPECT_EQ(r.world_epoch_file, epoch_file.string());
  ASSERT_TRUE(fs::exists(epoch_file));
  const Nanos epoch = readWorldEpoch(epoch_file.string());
  EXPECT_EQ(epoch, *r.world_epoch);

  const TruthTable truth((w.dir / "truth.csv").string());
  ASSERT_EQ(truth.serves(), 2U);
  // The session is the world clock from 0 to the last serve's truth end:
  // frames k = 0 .. while k / 125 < end.
  const auto frames = static_cast<std::uint64_t>(std::floor(truth.end() * 125.0));
  EXPECT_EQ(r.pairing.pairs, frames);

  std::array<int, 2> per_serve{0, 0};
  int outside = 0;
  double sum_sq = 0.0;
  double worst = 0.0;
  ASSERT_EQ(r.observations.size(), r.counts.observations);
  for (const wire::Observation& o : r.observations) {
    const double t = worldTimeOf(o.capture_time, epoch);
    int serve = -1;
    Eigen::Vector3d p;
    if (!truth.at(t, serve, p)) {
      ++outside;  // between serves there is no ball
      continue;
    }
    ++per_serve[static_cast<std::size_t>(serve)];
    const double e =
        (Eigen::Vector3d(o.position_m[0], o.position_m[1], o.position_m[2]) - p).norm();
    sum_sq += e * e;
    worst = std::max(worst, e);
  }
  EXPECT_EQ(outside, 0);
  // The summary's per-serve counts agree with this independent assignment.
  ASSERT_EQ(r.per_serve.size(), 2U);
  EXPECT_EQ(r.per_serve[0].observations, static_cast<std::uint64_t>(per_serve[0]));
  EXPECT_EQ(r.per_serve[1].observations, static_cast<std::uint64_t>(per_serve[1]));
  EXPECT_DOUBLE_EQ(r.per_serve[1].window.start_s, w.serves[1].launch.t);
  // The ball is in view for most of its ~0.8 s to the robot's end: > 60 frames each.
  EXPECT_GT(per_serve[0], 60);
  EXPECT_GT(per_serve[1], 60);
  const double rms = std::sqrt(sum_sq / static_cast<double>(per_serve[0] + per_serve[1]));
  // Vision accuracy (issue 5's goal is 2 mm RMS against exact truth; here
  // truth.csv's 1 kHz interpolation adds up to ~1 mm at the bounce).
  EXPECT_LT(rms, 0.003) << "worst " << worst;
  EXPECT_LT(worst, 0.02);

  // The source's own truth record agrees: recall and no false observations.
  ASSERT_TRUE(r.accuracy.has_value());
  EXPECT_EQ(r.accuracy->false_observations, 0U);
  EXPECT_LT(r.accuracy->rms_m, 0.002);
  EXPECT_GE(static_cast<double>(r.accuracy->detected),
            0.995 * static_cast<double>(r.accuracy->detectable));
}

TEST(VisionWorldTest, EmptyTableBetweenServesGivesNoObservation) {
  // Long gaps (4 s between launches, 1.2 s of truth each): 2.8 s of empty
  // table (skin blob and orange distractors still in the scene) per gap.
  const auto w = writeWorldTruth("long_gaps", 2, 4.0);
  const RunReport r = runVision(worldOptions(w.dir));
  ASSERT_FALSE(r.source_error) << r.error;
  const TruthTable truth((w.dir / "truth.csv").string());
  int outside = 0;
  int inside = 0;
  for (const wire::Observation& o : r.observations) {
    int serve = -1;
    Eigen::Vector3d p;
    (truth.at(worldTimeOf(o.capture_time, *r.world_epoch), serve, p) ? inside : outside)++;
  }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(inside, 120);
  EXPECT_GT(r.pairing.pairs, 5U * 125U);
}

TEST(VisionWorldTest, ObservationsCsvCarriesWorldTime) {
  const auto w = writeWorldTruth("csv", 1);
  AppOptions o = worldOptions(w.dir);
  o.observations_out = (w.dir.parent_path() / "csv_observations.csv").string();
  o.duration_s = 0.6;
  const RunReport r = runVision(o);
  ASSERT_FALSE(r.source_error) << r.error;
  EXPECT_EQ(r.pairing.pairs, 75U);  // --duration: 0.6 s at 125 fps
  ASSERT_EQ(r.per_serve.size(), 1U);
  EXPECT_EQ(r.per_serve[0].observations, r.observations.size());
  const auto lines = readLines(o.observations_out);
  ASSERT_EQ(lines.size(), r.observations.size() + 1);
  EXPECT_EQ(lines[0],
            "sequence,capture_time_ns,world_t_s,x,y,z,position_sigma_m,reprojection_error_px");
  ASSERT_GT(lines.size(), 10U);
  const wire::Observation& first = r.observations.front();
  long long capture = 0;
  double world_t = 0.0;
  ASSERT_EQ(std::sscanf(lines[1].c_str(), "%*u,%lld,%lf", &capture, &world_t), 2);
  EXPECT_EQ(capture, first.capture_time);
  EXPECT_NEAR(world_t, worldTimeOf(first.capture_time, *r.world_epoch), 1e-9);
  // Mid-exposure of frame k is at world time k / 125 + 1 ms.
  const double frames = (world_t - 0.001) * 125.0;
  EXPECT_NEAR(frames, std::round(frames), 1e-6);
}

TEST(VisionWorldTest, RealTimeWaitsForTheWorldStartAndStampsOnTheMonotonicClock) {
  const auto w = writeWorldTruth("realtime", 1);
  AppOptions o = worldOptions(w.dir);
  o.realtime = true;
  o.world_start_delay_s = 0.3;
  o.duration_s = 0.4;
  const Nanos before = monotonicNow();
  const RunReport r = runVision(o);
  const Nanos after = monotonicNow();
  ASSERT_FALSE(r.source_error) << r.error;
  ASSERT_TRUE(r.world_epoch.has_value());
  // World t = 0 is at least the start delay after start-up, on this clock.
  EXPECT_GE(*r.world_epoch, before + fromSeconds(0.3));
  EXPECT_LT(*r.world_epoch, after);
  // No frame exists before its exposure ends, so the run lasts past the
  // last frame's exposure on the world clock.
  EXPECT_GE(after, *r.world_epoch + fromSeconds(0.4 - 1.0 / 125.0 + 0.002));
  for (const wire::Observation& ob : r.observations) {
    EXPECT_GE(ob.capture_time, *r.world_epoch);
    EXPECT_LT(ob.capture_time, after);
  }
  EXPECT_EQ(readWorldEpoch((w.dir / kWorldEpochFileName).string()), *r.world_epoch);
}

TEST(VisionWorldTest, BadTruthIsAClearErrorNamingTheFile) {
  const auto w = writeWorldTruth("bad", 1);
  auto lines = readLines(w.dir / "truth.csv");
  lines[7] = "0,0.006,1,2";
  writeLines(w.dir / "truth.csv", lines);
  try {
    (void)runVision(worldOptions(w.dir));
    FAIL() << "a malformed truth.csv was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("truth.csv:8:"), std::string::npos) << e.what();
  }
  // No epoch for a run that never started.
  EXPECT_FALSE(fs::exists(w.dir / kWorldEpochFileName));

  AppOptions missing = worldOptions(w.dir);
  missing.world_dir.clear();
  EXPECT_THROW((void)runVision(missing), capture::SourceError);

  // Recording into the truth folder would overwrite truth.csv: refused,
  // however the folder is spelt.
  for (const std::string& same : {w.dir.string(), w.dir.string() + "/", w.dir.string() + "/."}) {
    AppOptions overwrite = worldOptions(w.dir);
    overwrite.record_to = same;
    EXPECT_THROW((void)runVision(overwrite), capture::SourceError) << same;
  }
}

TEST(VisionWorldTest, DurationAlsoCutsTheSyntheticSource) {
  AppOptions o;
  o.config_dir = TT_CONFIG_DIR;
  o.serves = 1;
  o.quiet = true;
  o.publish = false;
  o.realtime = false;
  o.duration_s = 0.5;
  const RunReport r = runVision(o);
  ASSERT_FALSE(r.source_error) << r.error;
  EXPECT_EQ(r.pairing.pairs, 62U);  // floor(0.5 * 125)
  EXPECT_FALSE(r.world_epoch.has_value());
  EXPECT_TRUE(r.per_serve.empty());
}

TEST(WorldEpochTest, RoundTripAndMalformedFiles) {
  const fs::path dir = fs::path(TT_BINARY_DIR) / "vision_world_test" / "epoch";
  fs::create_directories(dir);
  const std::string path = (dir / kWorldEpochFileName).string();
  writeWorldEpoch(path, 1234567890123456789LL);
  EXPECT_EQ(readWorldEpoch(path), 1234567890123456789LL);
  EXPECT_EQ(readLines(path), std::vector<std::string>{"1234567890123456789"});
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  for (const char* bad : {"", "12x", "1.5", "99999999999999999999", "1\n2"}) {
    std::ofstream(path, std::ios::trunc) << bad;
    EXPECT_THROW((void)readWorldEpoch(path), std::runtime_error) << "'" << bad << "'";
  }
  EXPECT_THROW((void)readWorldEpoch((dir / "absent.txt").string()), std::runtime_error);
  EXPECT_THROW(writeWorldEpoch((dir / "no" / "such" / "dir.txt").string(), 1), std::runtime_error);
}

}  // namespace
}  // namespace tt::vision_app
