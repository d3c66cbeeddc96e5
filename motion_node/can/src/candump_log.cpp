#include "tt/can/candump_log.hpp"

#include <cerrno>
#include <charconv>
#include <fstream>
#include <stdexcept>

namespace tt::can {
namespace {

constexpr std::uint32_t kErrFlag = 0x20000000U;  // CAN_ERR_FLAG, as candump prints it
constexpr char kHex[] = "0123456789ABCDEF";

int hexValue(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<LoggedFrame> fail(std::string* error, std::string message) {
  if (error) *error = std::move(message);
  return std::nullopt;
}

}  // namespace

std::size_t formatCandumpLine(const Frame& frame, std::string_view interface, char* out,
                              std::size_t capacity) noexcept {
  char buf[kCandumpLineMax + 32];
  if (interface.size() > 31) return 0;
  const Nanos t = frame.timestamp < 0 ? 0 : frame.timestamp;
  const auto sec = static_cast<unsigned long long>(t / kNanosPerSecond);
  const auto usec = static_cast<unsigned long>((t % kNanosPerSecond) / kNanosPerMicro);
  int n = std::snprintf(buf, sizeof buf, "(%010llu.%06lu) %.*s ", sec, usec,
                        static_cast<int>(interface.size()), interface.data());
  if (n < 0) return 0;
  std::size_t len = static_cast<std::size_t>(n);
  const bool wide = frame.extended || frame.error;
  const std::uint32_t id = frame.error ? (frame.id | kErrFlag) : frame.id;
  const int digits = wide ? 8 : 3;
  for (int i = digits - 1; i >= 0; --i) buf[len++] = kHex[(id >> (4 * i)) & 0xF];
  buf[len++] = '#';
  if (frame.rtr) {
    buf[len++] = 'R';
  } else {
    for (std::uint8_t i = 0; i < frame.dlc && i < 8; ++i) {
      buf[len++] = kHex[frame.data[i] >> 4];
      buf[len++] = kHex[frame.data[i] & 0xF];
    }
  }
  buf[len++] = '\n';
  if (len > capacity) return 0;
  for (std::size_t i = 0; i < len; ++i) out[i] = buf[i];
  return len;
}

CandumpWriter::~CandumpWriter() {
  close();
}

std::error_code CandumpWriter::open(const std::string& path, std::string interface) {
  close();
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) return {errno, std::system_category()};
  // A large buffer: a recorder of 5000 frames/s then writes every ~1600
  // lines, not every 100 (each write is a costly call under user-mode Linux).
  std::setvbuf(file_, nullptr, _IOFBF, std::size_t{1} << 16);
  interface_ = std::move(interface);
  lines_ = 0;
  return {};
}

void CandumpWriter::write(const Frame& frame) noexcept {
  if (!file_) return;
  char line[kCandumpLineMax + 40];
  const std::size_t n = formatCandumpLine(frame, interface_, line, sizeof line);
  if (n > 0 && std::fwrite(line, 1, n, file_) == n) ++lines_;
}

void CandumpWriter::flush() noexcept {
  if (file_) std::fflush(file_);
}

void CandumpWriter::close() noexcept {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

std::optional<LoggedFrame> parseCandumpLine(std::string_view line, std::string* error) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) {
    line.remove_suffix(1);
  }
  if (line.size() < 4 || line.front() != '(') {
    return fail(error, "expected '(seconds.micros)' at the start");
  }
  const auto close = line.find(')');
  const auto dot = line.find('.');
  if (close == std::string_view::npos || dot == std::string_view::npos || dot > close) {
    return fail(error, "timestamp is not '(seconds.micros)'");
  }
  unsigned long long sec = 0;
  unsigned long usec = 0;
  const char* b = line.data();
  if (std::from_chars(b + 1, b + dot, sec).ptr != b + dot) {
    return fail(error, "timestamp seconds are not a number");
  }
  const std::string_view frac = line.substr(dot + 1, close - dot - 1);
  if (frac.size() != 6 || std::from_chars(frac.data(), frac.data() + 6, usec).ptr != frac.end()) {
    return fail(error, "timestamp needs exactly 6 digits of microseconds");
  }
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return fail(error, "missing interface name");
  rest.remove_prefix(1);
  const auto space = rest.find(' ');
  if (space == std::string_view::npos || space == 0) return fail(error, "missing frame");
  LoggedFrame out;
  out.interface = std::string(rest.substr(0, space));
  std::string_view text = rest.substr(space + 1);
  const auto hash = text.find('#');
  if (hash == std::string_view::npos) return fail(error, "frame has no '#'");
  if (hash != 3 && hash != 8) {
    return fail(error, "identifier must have 3 (standard) or 8 (extended) hex digits");
  }
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hexValue(text[i]);
    if (v < 0) return fail(error, "identifier is not hexadecimal");
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  Frame& f = out.frame;
  if (hash == 8) {
    f.error = (id & kErrFlag) != 0;
    f.extended = !f.error;
    f.id = id & kMaxExtendedId;
  } else {
    if (id > kMaxStandardId) return fail(error, "standard identifier above 0x7FF");
    f.id = id;
  }
  std::string_view data = text.substr(hash + 1);
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    f.rtr = true;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') {
      f.dlc = static_cast<std::uint8_t>(data[1] - '0');
    } else if (data.size() != 1) {
      return fail(error, "remote frame has trailing characters");
    }
  } else {
    for (std::size_t i = 0; i < data.size();) {
      if (data[i] == '.') {  // candump's optional byte separators
        ++i;
        continue;
      }
      if (i + 1 >= data.size()) return fail(error, "odd number of hex digits in the data");
      const int hi = hexValue(data[i]);
      const int lo = hexValue(data[i + 1]);
      if (hi < 0 || lo < 0) return fail(error, "data is not hexadecimal");
      if (f.dlc == 8) return fail(error, "more than 8 data bytes");
      f.data[f.dlc++] = static_cast<std::uint8_t>((hi << 4) | lo);
      i += 2;
    }
  }
  f.timestamp = static_cast<Nanos>(sec) * kNanosPerSecond + static_cast<Nanos>(usec) * 1000;
  return out;
}

std::vector<LoggedFrame> readCandumpFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("candump log " + path + ": cannot open");
  std::vector<LoggedFrame> frames;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    std::string why;
    auto parsed = parseCandumpLine(line, &why);
    if (!parsed) {
      std::string message = "candump log ";
      message.append(path).append(":").append(std::to_string(number)).append(": ");
      message.append(why).append(" in '").append(line).append("'");
      throw std::runtime_error(message);
    }
    frames.push_back(std::move(*parsed));
  }
  return frames;
}

}  // namespace tt::can
