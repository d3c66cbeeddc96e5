// Truth files: exact round trip of the launch states, the sampled rows, and
// clear errors on malformed input.
#include "tt/world/truth_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tt/world/world_config.hpp"

namespace {

namespace fs = std::filesystem;

class TruthFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tt_world_truth_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    config_ = tt::world::loadWorldConfig(std::string(TT_CONFIG_DIR) + "/world.yaml");
    config_.serve_count = 3;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string errorReading(const std::string& text) const {
    std::ofstream(path("bad.csv")) << text;
    try {
      (void)tt::world::readTruth(path("bad.csv"));
    } catch (const tt::world::TruthFileError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  tt::world::WorldConfig config_;
};

}  // namespace

TEST_F(TruthFiles, ServesRoundTripExactly) {
  const auto serves = tt::world::planServes(config_);
  tt::world::writeServes(path("serves.csv"), serves);
  const auto back = tt::world::readServes(path("serves.csv"));
  ASSERT_EQ(back.size(), serves.size());
  for (std::size_t i = 0; i < serves.size(); ++i) {
    EXPECT_EQ(back[i].index, serves[i].index);
    EXPECT_EQ(back[i].seed, serves[i].seed);
    EXPECT_EQ(back[i].launch.t, serves[i].launch.t);
    EXPECT_EQ(back[i].launch.position, serves[i].launch.position);
    EXPECT_EQ(back[i].launch.velocity, serves[i].launch.velocity);
    EXPECT_EQ(back[i].launch.spin, serves[i].launch.spin);
    EXPECT_EQ(back[i].at_stroke_plane.position, serves[i].at_stroke_plane.position);
  }
}

TEST_F(TruthFiles, TruthRowsFollowTheFlight) {
  const auto serves = tt::world::planServes(config_);
  const double rate = 500.0;
  const double duration = 0.5;
  const auto rows =
      tt::world::writeTruth(path("truth.csv"), config_.ball.model, serves, rate, duration);
  const auto truth = tt::world::readTruth(path("truth.csv"));
  ASSERT_EQ(truth.size(), rows);
  // 0.5 s is shorter than any flight here: 251 samples per serve.
  EXPECT_EQ(rows, serves.size() * 251);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const auto& s = truth[k];
    const auto& serve = serves[static_cast<std::size_t>(s.serve)];
    const double expected_t = serve.launch.t + static_cast<double>(k % 251) / rate;
    EXPECT_NEAR(s.sample.state.t, expected_t, 1e-9);
  }
  EXPECT_NEAR((truth.front().sample.state.position - serves[0].launch.position).norm(), 0.0, 1e-6);
}

TEST_F(TruthFiles, MalformedFilesNameFileAndLine) {
  const std::string header = "serve,t_s,x,y,z,vx,vy,vz,wx,wy,wz,bounces\n";
  auto msg = errorReading("nonsense\n");
  EXPECT_NE(msg.find("bad.csv:1: expected the header"), std::string::npos) << msg;
  msg = errorReading(header + "0,0,1,2,3,4,5,6,7,8,9,0\n0,0.1,1,2,3\n");
  EXPECT_NE(msg.find("bad.csv:3: 5 fields, expected 12"), std::string::npos) << msg;
  msg = errorReading(header + "0,0,1,2,nan,4,5,6,7,8,9,0\n");
  EXPECT_NE(msg.find("bad.csv:2: field 5 'nan' is not a finite number"), std::string::npos) << msg;
  msg = errorReading(header + "0,0,1,2,3x,4,5,6,7,8,9,0\n");
  EXPECT_NE(msg.find("'3x'"), std::string::npos) << msg;
  try {
    (void)tt::world::readTruth(path("missing.csv"));
    ADD_FAILURE() << "no error for a missing file";
  } catch (const tt::world::TruthFileError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos);
  }
}
