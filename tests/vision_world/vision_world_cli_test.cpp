// vision_node --source world as the main job starts it: a clean exit with the
// usual statistics and the epoch file, and bad truth files as a one-line
// error naming file and line with exit code 2, never a crash.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include "world_truth_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using tt::testing::readLines;
using tt::testing::writeLines;
using tt::testing::writeWorldTruth;

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliRun run(const std::string& arguments) {
  const std::string command =
      std::string(TT_VISION_NODE) + " --config-dir " + TT_CONFIG_DIR + " " + arguments + " 2>&1";
  CliRun r;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) {
    return r;
  }
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe.get()) != nullptr) {
    r.output += buffer.data();
  }
  const int status = pclose(pipe.release());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(VisionWorldCliTest, RunsTheServesAndWritesTheEpoch) {
  const auto w = writeWorldTruth("cli_ok", 1);
  const CliRun r = run("--source world --truth " + w.dir.string() + " --fast --no-publish --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("world t = 0 is capture-clock (CLOCK_MONOTONIC)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("vision_node summary"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("world serves from " + w.dir.string() + " (1 serves"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("false observations 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("observations per serve (1 serves)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("serves without any: none"), std::string::npos) << r.output;
  const auto epoch = readLines(w.dir / "world_epoch_ns.txt");
  ASSERT_EQ(epoch.size(), 1U);
  EXPECT_NE(r.output.find("world t = 0 at capture-clock " + epoch[0] + " ns"), std::string::npos)
      << r.output;
}

TEST(VisionWorldCliTest, BadFilesNameFileAndLine) {
  const auto w = writeWorldTruth("cli_bad", 1);
  auto lines = readLines(w.dir / "serves.csv");
  lines[1] += ",5";
  writeLines(w.dir / "serves.csv", lines);
  CliRun r = run("--source world --truth " + w.dir.string() + " --fast --no-publish");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("serves.csv:2: 17 fields, expected 16"), std::string::npos) << r.output;

  fs::remove(w.dir / "serves.csv");
  r = run("--source world --truth " + w.dir.string() + " --fast --no-publish");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot read '" + (w.dir / "serves.csv").string() + "'"),
            std::string::npos)
      << r.output;

  r = run("--source world --fast --no-publish");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--source world needs --truth DIR"), std::string::npos) << r.output;

  r = run("--source world --truth " + (w.dir / "absent").string() + " --fast --no-publish");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("absent"), std::string::npos) << r.output;
}

}  // namespace
