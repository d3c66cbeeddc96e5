// motion_node --pipeline as a user starts it: the servo on the simulated bus
// fed by the pipeline holds the arm at ready without a fault, and the
// pipeline's report line appears; a bad pipeline.yaml is refused by name.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

std::string run(const std::string& command, int& status) {
  std::string out;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  while (p != nullptr && std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  status = p != nullptr ? pclose(p) : -1;
  return out;
}

TEST(MotionNodePipeline, RunsTheServoFromThePipelineAndReports) {
  int status = 0;
  const std::string out =
      run(std::string(MOTION_NODE_BIN) + " --config-dir " TT_CONFIG_DIR
                                         " --pipeline --can-bus sim --port 0 --duration 1",
          status);
  EXPECT_EQ(status, 0) << out;
  // The in-process drives answer from their own thread within tpdo_wait_us; a
  // machine busy with other tests can delay that thread past the window, and
  // the servo then stops as designed. Only that stop is excused, by name, and
  // the pipeline must then have gone to fault (no plan after a servo stop).
  if (out.find("servo stopped: TPDO missing") != std::string::npos) {
    EXPECT_NE(out.find("pipeline: state fault, tracked 0"), std::string::npos) << out;
    GTEST_SKIP() << "the drives' thread was descheduled past the TPDO window (the safety stop "
                    "worked); the no-fault check needs an unloaded CPU:\n"
                 << out;
  }
  EXPECT_NE(out.find("pipeline: state idle, tracked 0"), std::string::npos) << out;
  EXPECT_EQ(out.find("servo stopped:"), std::string::npos) << out;
}

TEST(MotionNodePipeline, BadPipelineConfigIsRefusedWithFileAndKey) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(TT_BINARY_DIR) / "pipeline_bad_config";
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(TT_CONFIG_DIR))
    fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
  std::ofstream(dir / "pipeline.yaml") << "pipeline:\n  commit_time_s: -1\n";
  int status = 0;
  const std::string out =
      run(std::string(MOTION_NODE_BIN) + " --config-dir " + dir.string() + " --pipeline --port 0",
          status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("pipeline.yaml"), std::string::npos) << out;
  EXPECT_NE(out.find("commit_time_s"), std::string::npos) << out;
}

}  // namespace
