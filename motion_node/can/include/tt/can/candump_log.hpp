// candump's log format, one frame a line, so can-utils (canplayer, log2asc,
// canlogserver ...) read our logs and we read theirs (candump -L):
//
//   (1436509052.249713) vcan0 123#DEADBEEF
//   (1436509052.250001) vcan0 12345678#00       extended id: 8 hex digits
//   (1436509052.250100) vcan0 701#R             remote frame
//   (1436509052.250200) vcan0 20000040#0000...  error frame (CAN_ERR_FLAG set)
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "tt/can/frame.hpp"

namespace tt::can {

/// Longest line formatCandumpLine produces (plus interface name).
constexpr std::size_t kCandumpLineMax = 64;

/// Writes one log line (with '\n') for `frame` at its timestamp into `out`;
/// returns its length, or 0 when `capacity` is too small. Never allocates.
std::size_t formatCandumpLine(const Frame& frame, std::string_view interface, char* out,
                              std::size_t capacity) noexcept;

/// Appends frames to a candump log file. write() formats on the stack and
/// uses stdio's buffer: no allocation per frame.
class CandumpWriter {
 public:
  CandumpWriter() = default;
  ~CandumpWriter();
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;

  /// Creates (truncates) `path`; frames are logged as seen on `interface`.
  std::error_code open(const std::string& path, std::string interface);
  void write(const Frame& frame) noexcept;
  void flush() noexcept;
  void close() noexcept;
  [[nodiscard]] std::uint64_t linesWritten() const noexcept { return lines_; }

 private:
  std::FILE* file_ = nullptr;
  std::string interface_;
  std::uint64_t lines_ = 0;
};

struct LoggedFrame {
  Frame frame;  // frame.timestamp = the line's time in ns
  std::string interface;
};

/// Parses one line; on a malformed line returns nullopt and, if `error` is
/// given, says what is wrong with it.
std::optional<LoggedFrame> parseCandumpLine(std::string_view line, std::string* error = nullptr);

/// Reads a whole log; throws std::runtime_error naming file, line number and
/// the problem on the first malformed line (empty lines are skipped).
std::vector<LoggedFrame> readCandumpFile(const std::string& path);

}  // namespace tt::can
