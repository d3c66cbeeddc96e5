// Test helpers: run a shell command and read the repository's files.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tt::testing {

struct CommandResult {
  int status = -1;     // exit status, or -1 if the command could not run or was killed
  std::string output;  // stdout, with stderr unless kept separate
  std::string errors;  // stderr when kept separate
};

enum class Stderr { kFolded, kSeparate };

/// Runs `command` through /bin/sh; stderr goes into `output` (kFolded) or into
/// `errors` (kSeparate, e.g. when stdout is to be parsed).
inline CommandResult runCommand(const std::string& command, Stderr stderr_mode = Stderr::kFolded) {
  CommandResult result;
  const std::string error_file = std::filesystem::temp_directory_path() /
                                 ("tt_cmd_stderr_" + std::to_string(::getpid()) + ".txt");
  const std::string redirect = stderr_mode == Stderr::kFolded ? " 2>&1" : " 2>'" + error_file + "'";
  FILE* pipe = ::popen(("{ " + command + "; }" + redirect).c_str(), "r");
  if (pipe == nullptr) {
    return result;
  }
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.output.append(buffer.data(), n);
  }
  const int raw = ::pclose(pipe);
  result.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  if (stderr_mode == Stderr::kSeparate) {
    std::ifstream in(error_file);
    std::ostringstream text;
    text << in.rdbuf();
    result.errors = text.str();
    std::filesystem::remove(error_file);
  }
  return result;
}

/// True if `program` is found on PATH.
inline bool haveProgram(const std::string& program) {
  return runCommand("command -v '" + program + "' >/dev/null").status == 0;
}

/// The source tree's root (TT_CONFIG_DIR is <root>/config).
inline std::filesystem::path sourceRoot() {
  return std::filesystem::path(TT_CONFIG_DIR).parent_path();
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace tt::testing
