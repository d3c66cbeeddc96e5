#include "tt/link/track_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "tt/v1/link.pb.h"
#include "tt/wire/framing.hpp"

namespace tt::link {

namespace {
// Track entries are small; a generous bound still catches a corrupt length.
constexpr std::size_t kMaxEntryBytes = std::size_t{64} * 1024;

std::vector<std::uint8_t> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("track file '" + path + "': cannot open: " + std::strerror(errno));
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TrackRecorder::TrackRecorder(const std::string& path, const std::string& recorded_by)
    : path_(path),
      frame_(kMaxEntryBytes + wire::kMaxLengthPrefixBytes),
      entry_(std::make_unique<tt::v1::TrackEntry>()) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("track file '" + path + "': cannot create: " + std::strerror(errno));
  }
  tt::v1::TrackHeader header;
  header.set_schema_version(tt::v1::SCHEMA_VERSION_CURRENT);
  header.set_recorded_by(recorded_by);
  const std::size_t n = wire::encodeFrame(header, frame_.data(), frame_.size(), kMaxEntryBytes);
  if (n == 0 || std::fwrite(frame_.data(), 1, n, file_) != n || std::fflush(file_) != 0) {
    std::fclose(file_);
    throw std::runtime_error("track file '" + path + "': cannot write the header");
  }
}

TrackRecorder::~TrackRecorder() {
  if (file_ != nullptr) std::fclose(file_);
}

bool TrackRecorder::write(const DeliveredObservation& item) {
  tt::v1::TrackEntry& entry = *entry_;
  wire::Observation as_sent = item.observation;
  as_sent.capture_time = item.sender_capture_time;
  wire::toProto(as_sent, *entry.mutable_observation());
  entry.set_capture_time_motion_ns(item.observation.capture_time);
  entry.set_receive_time_ns(item.receive_time);
  const auto name = item.producerName();
  entry.set_producer(name.data(), name.size());
  const std::size_t n = wire::encodeFrame(entry, frame_.data(), frame_.size(), kMaxEntryBytes);
  if (n == 0 || std::fwrite(frame_.data(), 1, n, file_) != n) {
    ++errors_;
    return false;
  }
  ++written_;
  return true;
}

void TrackRecorder::flush() {
  if (std::fflush(file_) != 0) ++errors_;
}

std::vector<TrackSample> readTrackFile(const std::string& path) {
  const auto bytes = slurp(path);
  wire::FrameDecoder decoder(kMaxEntryBytes);
  std::span<const std::uint8_t> input(bytes.data(), bytes.size());
  std::span<const std::uint8_t> payload;
  std::vector<TrackSample> out;
  bool header_seen = false;
  while (!input.empty()) {
    const std::size_t offset = bytes.size() - input.size();
    const auto status = decoder.next(input, payload);
    auto fail = [&](const std::string& what) {
      throw std::runtime_error(fmt::format("track file '{}': {} at byte {}", path, what, offset));
    };
    if (status == wire::DecodeStatus::kNeedMore) fail("truncated entry");
    if (status != wire::DecodeStatus::kFrame) fail(wire::toString(status));
    const int size = static_cast<int>(payload.size());
    if (!header_seen) {
      tt::v1::TrackHeader header;
      if (!header.ParseFromArray(payload.data(), size)) fail("unparseable header");
      if (header.schema_version() != tt::v1::SCHEMA_VERSION_CURRENT) {
        fail("schema version " + std::to_string(header.schema_version()) + " (expected " +
             std::to_string(tt::v1::SCHEMA_VERSION_CURRENT) + ")");
      }
      header_seen = true;
      continue;
    }
    tt::v1::TrackEntry entry;
    if (!entry.ParseFromArray(payload.data(), size)) fail("unparseable entry");
    TrackSample sample;
    if (!wire::fromProto(entry.observation(), sample.observation)) fail("too many image centres");
    sample.capture_time_motion = entry.capture_time_motion_ns();
    sample.receive_time = entry.receive_time_ns();
    sample.producer = entry.producer();
    out.push_back(std::move(sample));
  }
  if (!header_seen) throw std::runtime_error("track file '" + path + "': empty");
  return out;
}

std::vector<TrackSample> readCsvTrack(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("CSV track '" + path + "': cannot open: " + std::strerror(errno));
  }
  std::vector<TrackSample> out;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    double v[4];
    int fields = 0;
    std::stringstream ss(line);
    std::string cell;
    bool numeric = true;
    while (std::getline(ss, cell, ',')) {
      if (fields >= 4) {
        numeric = false;
        break;
      }
      char* end = nullptr;
      v[fields] = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0') numeric = false;
      ++fields;
    }
    if (!numeric || fields != 4) {
      // The first non-comment line may be a header such as "t,x,y,z".
      if (out.empty() && line_number == 1) continue;
      throw std::runtime_error(fmt::format(
          "CSV track '{}' line {}: expected 't,x,y,z' numbers, got '{}'", path, line_number, line));
    }
    TrackSample s;
    s.observation.sequence = out.size() + 1;
    s.observation.capture_time = fromSeconds(v[0]);
    s.observation.position_m = {v[1], v[2], v[3]};
    if (!out.empty() && s.observation.capture_time < out.back().observation.capture_time) {
      throw std::runtime_error("CSV track '" + path + "' line " + std::to_string(line_number) +
                               ": time goes backwards");
    }
    out.push_back(s);
  }
  return out;
}

std::vector<TrackSample> readAnyTrack(const std::string& path) {
  // A recorded track starts with a small header frame: a varint length, then
  // field 1 (schema_version) tag 0x08. CSV starts with text.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("track '" + path + "': cannot open: " + std::strerror(errno));
  char head[2] = {0, 0};
  in.read(head, 2);
  if (in.gcount() == 2 && static_cast<unsigned char>(head[0]) < 0x80 && head[1] == 0x08) {
    return readTrackFile(path);
  }
  return readCsvTrack(path);
}

}  // namespace tt::link
