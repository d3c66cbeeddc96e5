// tt_export_mcap: a rally's logs (the folder of scripts/main_job.sh) as one
// MCAP file for Foxglove (docs/viewer.md).
//   tt_export_mcap --rally out/rally [--config config/world.yaml] [--out FILE]
// Reads and checks the logs, builds the messages (rally_messages.hpp) and
// streams them as JSON lines to mcap_writer.mjs, which writes the file with
// @mcap/core (this build's npm packages).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "tt/core/log.hpp"
#include "tt/kinematics/arm_model.hpp"
#include "tt/rally_export/rally_messages.hpp"
#include "tt/world/world_config.hpp"

namespace {

namespace fs = std::filesystem;

// Quotes a path for the shell of popen.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

int run(const std::string& rally_dir, const std::string& config_path, const std::string& out) {
  const auto config = tt::world::loadWorldConfig(config_path);
  const auto arm = tt::kinematics::ArmModel::loadFile(config.robot_config_path);
  const auto logs = tt::rally_export::readRallyLogs(rally_dir);
  spdlog::info("{}: {} serves, {} joint samples, {} ball-log rows", rally_dir, logs.serves.size(),
               logs.feedback.measured.size(), logs.ball_log.size());
  const auto messages = tt::rally_export::rallyMessages(logs, config, arm);

  const std::string command =
      fmt::format("{} {} --out {} --descriptors {} --proto-dir {} --node-modules {}",
                  quoted(TT_NODE), quoted(TT_MCAP_WRITER), quoted(out), quoted(TT_MCAP_DESCRIPTORS),
                  quoted(TT_PROTO_DIR), quoted(TT_MCAP_NODE_MODULES));
  std::FILE* pipe = popen(command.c_str(), "w");
  if (pipe == nullptr) throw std::runtime_error(fmt::format("cannot start '{}'", command));
  std::string channels = R"({"channels":[)";
  for (std::size_t i = 0; i < messages.channels.size(); ++i) {
    const auto& c = messages.channels[i];
    channels += fmt::format(R"({}{{"topic":"{}","schema":"{}","encoding":"{}"}})", i ? "," : "",
                            c.topic, c.schema, c.encoding);
  }
  channels += "]}\n";
  bool written = std::fputs(channels.c_str(), pipe) >= 0;
  std::size_t done = 0;
  for (const auto& m : messages.messages) {
    if (!written) break;
    written = std::fprintf(pipe,
                           R"({"c":%zu,"t":"%lld","m":%s})"
                           "\n",
                           m.channel, static_cast<long long>(m.log_time_ns), m.json.c_str()) > 0;
    if (++done % 20000 == 0) spdlog::info("{}/{} messages", done, messages.messages.size());
  }
  const int status = pclose(pipe);
  if (!written || status != 0) {
    throw std::runtime_error(
        fmt::format("the MCAP writer failed (status {}): {}", status, command));
  }
  spdlog::info("wrote {} messages on {} channels to {}", messages.messages.size(),
               messages.channels.size(), out);
  return 0;
}

}  // namespace

// NOLINTNEXTLINE(bugprone-exception-escape): CLI11 throws only for a programming error
int main(int argc, char** argv) {
  CLI::App app{"tt_export_mcap: a rally's logs as one MCAP file (Foxglove)"};
  std::string rally_dir, config_path = "config/world.yaml", out;
  app.add_option("--rally", rally_dir, "rally folder (scripts/main_job.sh --out)")->required();
  app.add_option("--config", config_path, "world config (its ball physics and robot.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "MCAP file (default <rally>/rally.mcap)");
  CLI11_PARSE(app, argc, argv);
  try {
    tt::log::setup("tt_export_mcap", "info");
    if (out.empty()) out = (fs::path(rally_dir) / "rally.mcap").string();
    return run(rally_dir, config_path, out);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
