// World truth for the tests, written with sim/world's own planner and writer
// (world_sim serve does the same): the serves of config/world.yaml, a shorter
// interval so the tests stay quick.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tt/world/serve_plan.hpp"
#include "tt/world/truth_file.hpp"
#include "tt/world/world_config.hpp"

namespace tt::testing {

struct WorldTruth {
  std::filesystem::path dir;
  tt::world::WorldConfig config;
  std::vector<tt::world::PlannedServe> serves;
};

inline WorldTruth writeWorldTruth(const std::string& name, int serves,
                                  double serve_interval_s = 2.0) {
  WorldTruth w;
  w.dir = std::filesystem::path(TT_BINARY_DIR) / "vision_world_test" / name;
  std::filesystem::remove_all(w.dir);
  std::filesystem::create_directories(w.dir);
  w.config = tt::world::loadWorldConfig(std::string(TT_CONFIG_DIR) + "/world.yaml");
  w.config.serve_count = serves;
  w.config.serve_interval_s = serve_interval_s;
  w.serves = tt::world::planServes(w.config);
  tt::world::writeServes((w.dir / "serves.csv").string(), w.serves);
  tt::world::writeTruth((w.dir / "truth.csv").string(), w.config.ball.model, w.serves,
                        w.config.truth_rate_hz, w.config.truth_duration_s);
  return w;
}

inline std::vector<std::string> readLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  return lines;
}

inline void writeLines(const std::filesystem::path& path, const std::vector<std::string>& lines) {
  std::ofstream out(path, std::ios::trunc);
  for (const std::string& line : lines) {
    out << line << '\n';
  }
}

}  // namespace tt::testing
