// Recorded stereo sequences: a folder of lossless PNG images plus index.csv
//   side,frame_id,capture_time_ns,file
//   left,0,1234567890,left_000000.png
// one line per frame in arrival order. RecordingWriter makes one (e.g. from a
// synthetic run); RecordedSource replays it as fast as possible or at the
// original pace.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "tt/capture/frame_source.hpp"

namespace tt::capture {

class RecordingWriter {
 public:
  /// Creates `folder` (and parents) if needed; throws SourceError naming the
  /// folder when it cannot, or when it already holds an index.csv.
  explicit RecordingWriter(const std::string& folder);
  /// Writes the image and its index line; throws SourceError on I/O failure.
  void write(const Frame& frame);
  [[nodiscard]] std::size_t framesWritten() const noexcept { return count_; }
  [[nodiscard]] const std::string& folder() const noexcept { return folder_; }

 private:
  std::string folder_;
  std::ofstream index_;
  std::size_t count_ = 0;
};

struct RecordedSourceSettings {
  std::string folder;
  /// Sleep between frames so they arrive at their recorded spacing.
  bool paced = false;
  /// Re-stamp capture times onto this host's monotonic clock (keeps the
  /// recorded spacing); needed when observations go to a live motion_node.
  bool restamp = false;
};

class RecordedSource final : public FrameSource {
 public:
  /// Reads and validates index.csv (every line, every referenced file
  /// exists); throws SourceError naming file and line.
  explicit RecordedSource(const RecordedSourceSettings& settings);

  ReadStatus read(Frame& out) noexcept override;
  [[nodiscard]] const std::string& lastError() const noexcept override { return error_; }
  [[nodiscard]] std::string description() const override;
  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }

 private:
  struct Entry {
    camera::Side side;
    std::uint64_t frame_id;
    Nanos capture_time;
    std::string path;
  };
  RecordedSourceSettings settings_;
  std::vector<Entry> entries_;
  std::size_t next_ = 0;
  Nanos start_wall_ = 0;
  std::string error_;
};

}  // namespace tt::capture
