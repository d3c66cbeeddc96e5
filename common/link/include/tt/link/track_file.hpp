// Track files: what motion_node records (a TrackHeader then TrackEntry frames,
// varint-delimited protobuf), and CSV tracks "t,x,y,z" (t in seconds), both
// read into the same in-memory form for the replay client.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tt/core/time.hpp"
#include "tt/link/delivered.hpp"
#include "tt/wire/observation.hpp"

namespace tt::v1 {
class TrackEntry;
}

namespace tt::link {

/// One recorded observation. `observation.capture_time` is the sender's clock.
struct TrackSample {
  wire::Observation observation;
  Nanos capture_time_motion = 0;  ///< consumer clock (0 for CSV tracks)
  Nanos receive_time = 0;         ///< consumer clock (0 for CSV tracks)
  std::string producer;
};

/// Appends entries to a track file. Buffered; flush() after each batch so a
/// killed process loses at most the current batch.
class TrackRecorder {
 public:
  /// Creates or truncates `path`; throws std::runtime_error naming it on failure.
  TrackRecorder(const std::string& path, const std::string& recorded_by);
  ~TrackRecorder();
  TrackRecorder(const TrackRecorder&) = delete;
  TrackRecorder& operator=(const TrackRecorder&) = delete;

  /// Returns false on a write error (counted; recording continues).
  bool write(const DeliveredObservation& item);
  void flush();
  [[nodiscard]] std::uint64_t written() const noexcept { return written_; }
  [[nodiscard]] std::uint64_t errors() const noexcept { return errors_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<std::uint8_t> frame_;
  std::unique_ptr<tt::v1::TrackEntry> entry_;  // reused: steady-state writes do not allocate
  std::uint64_t written_ = 0;
  std::uint64_t errors_ = 0;
};

/// Reads a whole recorded track; throws std::runtime_error naming the file
/// and the byte offset of the first malformed entry.
std::vector<TrackSample> readTrackFile(const std::string& path);
/// Reads "t,x,y,z" lines (an optional header line, '#' comments); sequence is
/// the 1-based row number. Throws naming file and line on bad input.
std::vector<TrackSample> readCsvTrack(const std::string& path);
/// Chooses by content: a recorded track starts with its header frame.
std::vector<TrackSample> readAnyTrack(const std::string& path);

}  // namespace tt::link
