// Validates docker/compose.yaml with `docker-compose config` (which parses and
// normalises it without a Docker engine) and checks what the robot needs of
// it: the three services, each built from its own Dockerfile and sharing the
// host's network namespace so that vcan0 is visible.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "run_command.hpp"

namespace fs = std::filesystem;
using tt::testing::haveProgram;
using tt::testing::readText;
using tt::testing::runCommand;
using tt::testing::sourceRoot;

namespace {

class Compose : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!haveProgram("docker-compose")) {
      GTEST_SKIP() << "docker-compose is not installed (Debian package docker-compose); compose "
                      "file not validated";
    }
  }
  // `docker-compose config` of `file` with optional environment assignments.
  static tt::testing::CommandResult config(const fs::path& file, const std::string& env = "") {
    // -p fixes the project name so the output does not depend on the folder.
    return runCommand("cd '" + sourceRoot().string() + "' && env -u TT_CAN_IFACE " + env +
                          " docker-compose -p tt --project-directory docker -f '" + file.string() +
                          "' config",
                      tt::testing::Stderr::kSeparate);
  }
};

bool contains(const YAML::Node& sequence, const std::string& value) {
  for (const auto& item : sequence) {
    if (item.as<std::string>() == value) {
      return true;
    }
  }
  return false;
}

}  // namespace

TEST_F(Compose, FileIsValidAndRunsTheThreeNodesOnTheHostNetwork) {
  const auto result = config(sourceRoot() / "docker/compose.yaml");
  ASSERT_EQ(result.status, 0) << result.errors;
  const YAML::Node doc = YAML::Load(result.output);
  const YAML::Node services = doc["services"];
  ASSERT_TRUE(services.IsMap()) << result.output;

  std::set<std::string> names;
  for (const auto& service : services) {
    names.insert(service.first.as<std::string>());
  }
  EXPECT_EQ(names, (std::set<std::string>{"drive_emulator", "motion_node", "vision_node"}));

  for (const auto& name : names) {
    SCOPED_TRACE(name);
    const YAML::Node service = services[name];
    EXPECT_EQ(service["network_mode"].as<std::string>(""), "host")
        << "CAN needs the host's namespace";
    ASSERT_TRUE(service["build"].IsMap());
    EXPECT_EQ(fs::canonical(service["build"]["context"].as<std::string>()),
              fs::canonical(sourceRoot()));
    const std::string dockerfile = service["build"]["dockerfile"].as<std::string>("");
    EXPECT_EQ(dockerfile, "docker/" + name + ".Dockerfile");
    EXPECT_TRUE(fs::exists(sourceRoot() / dockerfile)) << dockerfile;
    EXPECT_EQ(service["image"].as<std::string>(""), "tt/" + name + ":latest");
  }
  // The CAN users name the interface; the link users start after their peer.
  EXPECT_TRUE(contains(services["drive_emulator"]["command"], "vcan0"));
  EXPECT_TRUE(contains(services["motion_node"]["command"], "vcan0"));
  EXPECT_TRUE(services["motion_node"]["depends_on"]["drive_emulator"].IsDefined());
  EXPECT_TRUE(services["vision_node"]["depends_on"]["motion_node"].IsDefined());
}

TEST_F(Compose, ConfigArgumentsNameFilesTheImagesCarry) {
  // The images hold config/ at /opt/tt/config with /opt/tt the working
  // directory, so "config/x.yaml" in a command must exist in the source tree.
  const auto result = config(sourceRoot() / "docker/compose.yaml");
  ASSERT_EQ(result.status, 0) << result.errors;
  const YAML::Node services = YAML::Load(result.output)["services"];
  int checked = 0;
  for (const auto& service : services) {
    const YAML::Node command = service.second["command"];
    for (std::size_t i = 0; i + 1 < command.size(); ++i) {
      const std::string flag = command[i].as<std::string>();
      if (flag == "--config" || flag == "-c" || flag == "--config-dir") {
        const fs::path path = sourceRoot() / command[i + 1].as<std::string>();
        EXPECT_TRUE(flag == "--config-dir" ? fs::is_directory(path) : fs::is_regular_file(path))
            << service.first.as<std::string>() << ": " << flag << " " << path;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 3);  // one per service
}

TEST_F(Compose, CanInterfaceComesFromTheEnvironment) {
  const auto result = config(sourceRoot() / "docker/compose.yaml", "TT_CAN_IFACE=can1");
  ASSERT_EQ(result.status, 0) << result.errors;
  const YAML::Node services = YAML::Load(result.output)["services"];
  EXPECT_TRUE(contains(services["drive_emulator"]["command"], "can1"));
  EXPECT_TRUE(contains(services["motion_node"]["command"], "can1"));
  EXPECT_FALSE(contains(services["motion_node"]["command"], "vcan0"));
}

TEST_F(Compose, ValidationRejectsABrokenFile) {
  // The check above is only worth something if docker-compose config fails on
  // a bad file: a misspelt key in a copy of ours must be refused.
  std::string text = readText(sourceRoot() / "docker/compose.yaml");
  const std::string key = "\n  network_mode:";  // the key, not the comment that names it
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, key.size(), "\n  network_mood:");
  const fs::path broken =
      fs::temp_directory_path() / ("tt_compose_broken_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(broken) << text;
  const auto result = config(broken);
  fs::remove(broken);
  EXPECT_NE(result.status, 0) << result.errors;
  EXPECT_NE(result.errors.find("network_mood"), std::string::npos) << result.errors;
}
