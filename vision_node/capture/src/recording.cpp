#include "tt/capture/recording.hpp"

#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

namespace tt::capture {
namespace {

namespace fs = std::filesystem;

constexpr const char* kIndexName = "index.csv";
constexpr const char* kHeader = "side,frame_id,capture_time_ns,file";

template <typename T>
bool parseInteger(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

}  // namespace

RecordingWriter::RecordingWriter(const std::string& folder) : folder_(folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) {
    throw SourceError(fmt::format("cannot create recording folder {}: {}", folder, ec.message()));
  }
  const fs::path index = fs::path(folder) / kIndexName;
  if (fs::exists(index)) {
    throw SourceError(fmt::format("recording folder {} already holds {}; refusing to overwrite",
                                  folder, kIndexName));
  }
  index_.open(index);
  if (!index_) {
    throw SourceError(fmt::format("cannot write {}", index.string()));
  }
  index_ << kHeader << '\n';
}

void RecordingWriter::write(const Frame& frame) {
  const std::string name =
      fmt::format("{}_{:06d}.png", camera::sideName(frame.side), frame.frame_id);
  const fs::path path = fs::path(folder_) / name;
  // Fast PNG compression: recording a 125 fps run must not take minutes.
  if (frame.image.empty() ||
      !cv::imwrite(path.string(), frame.image, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
    throw SourceError(fmt::format("cannot write image {}", path.string()));
  }
  index_ << camera::sideName(frame.side) << ',' << frame.frame_id << ',' << frame.capture_time
         << ',' << name << '\n';
  index_.flush();
  if (!index_) {
    throw SourceError(fmt::format("cannot append to {}/{}", folder_, kIndexName));
  }
  ++count_;
}

RecordedSource::RecordedSource(const RecordedSourceSettings& settings) : settings_(settings) {
  const fs::path index = fs::path(settings.folder) / kIndexName;
  std::ifstream file(index);
  if (!file) {
    throw SourceError(fmt::format("cannot open recording index {}", index.string()));
  }
  std::string line;
  if (!std::getline(file, line) || line != kHeader) {
    throw SourceError(
        fmt::format("{}:1: expected the header '{}', got '{}'", index.string(), kHeader, line));
  }
  int line_number = 1;
  while (std::getline(file, line)) {
    ++line_number;
    if (line.empty()) {
      continue;
    }
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) {
      fields.push_back(field);
    }
    const auto bad = [&](const std::string& why) {
      return SourceError(fmt::format("{}:{}: {} in '{}'", index.string(), line_number, why, line));
    };
    if (fields.size() != 4) {
      throw bad("expected 4 comma-separated fields");
    }
    Entry entry;
    if (fields[0] == "left") {
      entry.side = camera::Side::kLeft;
    } else if (fields[0] == "right") {
      entry.side = camera::Side::kRight;
    } else {
      throw bad("side must be 'left' or 'right'");
    }
    if (!parseInteger(fields[1], entry.frame_id)) {
      throw bad("frame_id is not a non-negative integer");
    }
    if (!parseInteger(fields[2], entry.capture_time)) {
      throw bad("capture_time_ns is not an integer");
    }
    if (fields[3].empty() || fields[3].find('/') != std::string::npos) {
      throw bad("file must be a plain file name inside the folder");
    }
    entry.path = (fs::path(settings.folder) / fields[3]).string();
    if (!fs::is_regular_file(entry.path)) {
      throw bad(fmt::format("image {} does not exist", entry.path));
    }
    entries_.push_back(std::move(entry));
  }
}

ReadStatus RecordedSource::read(Frame& out) noexcept {
  if (next_ >= entries_.size()) {
    return ReadStatus::kEndOfStream;
  }
  const Entry& entry = entries_[next_];
  try {
    const Nanos first_time = entries_.front().capture_time;
    if (next_ == 0) {
      start_wall_ = monotonicNow();
    }
    if (settings_.paced) {
      sleepUntil(start_wall_ + (entry.capture_time - first_time));
    }
    cv::Mat image = cv::imread(entry.path, cv::IMREAD_COLOR);
    if (image.empty()) {
      error_ = fmt::format("cannot decode image {}", entry.path);
      return ReadStatus::kError;
    }
    image.copyTo(out.image);  // keeps the caller's buffer when the size matches
    out.side = entry.side;
    out.frame_id = entry.frame_id;
    out.capture_time =
        settings_.restamp ? start_wall_ + (entry.capture_time - first_time) : entry.capture_time;
  } catch (const std::exception& e) {
    error_ = fmt::format("reading {}: {}", entry.path, e.what());
    return ReadStatus::kError;
  }
  ++next_;
  return ReadStatus::kFrame;
}

std::string RecordedSource::description() const {
  return fmt::format("recorded sequence {} ({} frames{})", settings_.folder, entries_.size(),
                     settings_.paced ? ", paced" : "");
}

}  // namespace tt::capture
