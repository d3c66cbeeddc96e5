// world_sim as a user runs it: `serve` writes the truth, a joint log is made
// for some serves (the position IK holding the racket in the ball's path, the
// rest at the ready posture), `score` prints the summary, writes the outcomes
// and the PNG plots. Also: bad input gives a clear error, not a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tt/kinematics/clik.hpp"
#include "tt/world/contact.hpp"
#include "tt/world/racket_track.hpp"
#include "tt/world/serve_plan.hpp"
#include "tt/world/truth_file.hpp"

namespace {

namespace fs = std::filesystem;
using tt::kinematics::JointVector;

const std::string kWorldSim = std::string(TT_BINARY_DIR) + "/sim/world/world_sim";
const std::string kWorldYaml = std::string(TT_CONFIG_DIR) + "/world.yaml";

struct Run {
  int status = -1;
  std::string output;
};

Run run(const std::string& args) {
  Run r;
  FILE* pipe = ::popen((kWorldSim + " " + args + " 2>&1").c_str(), "r");
  if (pipe == nullptr) {
    return r;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    r.output.append(buffer.data(), n);
  }
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

bool isPng(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> magic{};
  in.read(magic.data(), magic.size());
  return in && std::string(magic.data(), 8) == "\x89PNG\r\n\x1a\n";
}

class WorldSimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tt_world_sim_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(WorldSimCli, ServeThenScoreWritesSummaryOutcomesAndPlots) {
  const auto serve = run("--config " + kWorldYaml + " serve --serves 4 --out " + dir_.string());
  ASSERT_EQ(serve.status, 0) << serve.output;
  EXPECT_NE(serve.output.find("planned 4/4 serves"), std::string::npos) << serve.output;
  const auto serves = tt::world::readServes((dir_ / "serves.csv").string());
  ASSERT_EQ(serves.size(), 4U);

  // Joint log: the ready posture, except serves 0..3 where the IK can face the ball.
  const auto config = tt::world::loadWorldConfig(kWorldYaml);
  const auto arm = tt::kinematics::ArmModel::loadFile(config.robot_config_path);
  std::vector<tt::world::JointSample> log;
  int held = 0;
  for (const auto& s : serves) {
    JointVector q = arm.ready();
    // serves.csv keeps the crossing's time and position: its velocity comes
    // from re-flying the launch with this ball's world physics.
    tt::ball::BallState at_plane = s.launch;
    ASSERT_TRUE(tt::world::advanceBall(tt::world::ballPhysics(config.physics, s.seed).model,
                                       at_plane, s.at_stroke_plane.t));
    ASSERT_LT((at_plane.position - s.at_stroke_plane.position).norm(), 1e-6);
    const tt::ball::Vec3 dir = at_plane.velocity.normalized();
    tt::kinematics::ClikWorkspace ws;
    for (int turn = 0; turn < 12; ++turn) {
      Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
      target.linear() =
          Eigen::AngleAxisd(turn * M_PI / 6.0, -dir).toRotationMatrix() *
          Eigen::Quaterniond::FromTwoVectors(tt::ball::Vec3::UnitZ(), -dir).toRotationMatrix();
      target.translation() = s.at_stroke_plane.position + 0.02 * dir;
      JointVector solved;
      if (tt::kinematics::solvePose(arm, {}, {}, ws, target, arm.ready(), solved) ==
          tt::kinematics::Result::Ok) {
        q = solved;
        ++held;
        break;
      }
    }
    for (int k = 0; k * 0.003 < config.serve_interval_s; ++k) {
      log.push_back({s.launch.t + k * 0.003, q});
    }
  }
  ASSERT_GE(held, 1);
  tt::world::writeJointLog((dir_ / "joints.csv").string(), log);

  const auto score = run("--config " + kWorldYaml + " score --truth " + dir_.string() +
                         " --joints " + (dir_ / "joints.csv").string());
  ASSERT_EQ(score.status, 0) << score.output;
  EXPECT_NE(score.output.find("serves                              4"), std::string::npos)
      << score.output;
  EXPECT_NE(score.output.find("with drive feedback               4"), std::string::npos)
      << score.output;
  // Where the balls came from (serve's incoming.txt): the default real rally
  // balls, or the launcher when the shared data folder is absent.
  EXPECT_NE(score.output.find("balls drawn"), std::string::npos) << score.output;
  EXPECT_NE(score.output.find("reachable of all balls drawn"), std::string::npos) << score.output;
  EXPECT_TRUE(fs::exists(dir_ / "incoming.txt"));
  EXPECT_NE(score.output.find("hit                                 " + std::to_string(held)),
            std::string::npos)
      << score.output;
  EXPECT_TRUE(fs::exists(dir_ / "summary.txt"));
  std::ifstream outcomes(dir_ / "outcomes.csv");
  int rows = 0;
  for (std::string line; std::getline(outcomes, line);) {
    ++rows;
  }
  EXPECT_EQ(rows, 5);  // header + 4 serves
  for (const char* png : {"_side.png", "_top.png", "_joints.png"}) {
    bool found = false;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (name.size() > 12 && name.ends_with(png)) {
        found = true;
        EXPECT_TRUE(isPng(entry.path())) << name;
      }
    }
    EXPECT_TRUE(found) << png;
  }
}

TEST_F(WorldSimCli, BadInputIsAClearErrorNotACrash) {
  // A joint log with a short row.
  std::ofstream(dir_ / "bad.csv") << "t_s,q1,q2,q3,q4,q5,q6,q7\n0.0,1,2\n";
  ASSERT_EQ(run("--config " + kWorldYaml + " serve --serves 1 --out " + dir_.string()).status, 0);
  auto r = run("--config " + kWorldYaml + " score --truth " + dir_.string() + " --joints " +
               (dir_ / "bad.csv").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("bad.csv:2: 3 fields, expected 8"), std::string::npos) << r.output;
  // A config with a misspelt key.
  std::ifstream in(kWorldYaml);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("serves: 50"), 10, "serfs: 50");
  std::ofstream(dir_ / "world.yaml") << text;
  fs::copy_file(std::string(TT_CONFIG_DIR) + "/ball.yaml", dir_ / "ball.yaml");
  r = run("--config " + (dir_ / "world.yaml").string() + " serve --out " + dir_.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("world.serves"), std::string::npos) << r.output;
  // No subcommand: usage error.
  EXPECT_NE(run("--config " + kWorldYaml).status, 0);
}
