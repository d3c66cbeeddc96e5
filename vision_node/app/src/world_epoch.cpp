#include "tt/vision_app/world_epoch.hpp"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tt::vision_app {

void writeWorldEpoch(const std::string& path, Nanos epoch) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << epoch << '\n';
    out.flush();
    if (!out) {
      throw std::runtime_error("cannot write the world epoch file '" + temporary + "'");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    throw std::runtime_error("cannot rename '" + temporary + "' to '" + path +
                             "': " + error.message());
  }
}

Nanos readWorldEpoch(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot read the world epoch file '" + path + "'");
  }
  std::string line;
  std::getline(in, line);
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(line.c_str(), &end, 10);
  std::string rest;
  if (line.empty() || end != line.c_str() + line.size() || errno != 0 || (in >> rest)) {
    throw std::runtime_error(path + ":1: expected one integer (capture-clock ns), got '" + line +
                             "'");
  }
  return static_cast<Nanos>(value);
}

}  // namespace tt::vision_app
