// Framing of messages on a byte stream: varint length (as protobuf's delimited
// streams) then the payload. The decoder accepts the stream split anywhere and
// reports malformed input as a result; it never throws and never allocates
// after construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace google::protobuf {
class MessageLite;
}

namespace tt::wire {

/// Default largest payload accepted (a BallObservation is under 200 bytes).
inline constexpr std::size_t kDefaultMaxFrameBytes = std::size_t{64} * 1024;
/// A varint of a 32-bit length takes at most five bytes.
inline constexpr std::size_t kMaxLengthPrefixBytes = 5;

/// Writes `value` as a varint into `out` (at least 10 bytes); returns bytes written.
std::size_t writeVarint(std::uint64_t value, std::uint8_t* out) noexcept;

/// Serialises `message` with its length prefix into `out` (capacity bytes).
/// Returns the frame size, or 0 if it does not fit or exceeds max_frame_bytes.
std::size_t encodeFrame(const google::protobuf::MessageLite& message, std::uint8_t* out,
                        std::size_t capacity,
                        std::size_t max_frame_bytes = kDefaultMaxFrameBytes) noexcept;

/// Appends a frame to `out` (allocating; for start-up and files, not hot paths).
bool appendFrame(const google::protobuf::MessageLite& message, std::vector<std::uint8_t>& out,
                 std::size_t max_frame_bytes = kDefaultMaxFrameBytes);

enum class DecodeStatus {
  kFrame,            ///< `payload` holds one complete frame
  kNeedMore,         ///< all input consumed, no complete frame yet
  kOversize,         ///< length prefix above the maximum: the stream is unusable
  kBadLengthPrefix,  ///< varint longer than kMaxLengthPrefixBytes: unusable
};

const char* toString(DecodeStatus status) noexcept;

class FrameDecoder {
 public:
  explicit FrameDecoder(std::size_t max_frame_bytes = kDefaultMaxFrameBytes);

  /// Consumes bytes from the front of `input` until one frame is complete
  /// (kFrame: `payload` views it, valid until the next call), the input is
  /// exhausted (kNeedMore) or the stream is malformed (sticky until reset()).
  /// `payload` may point into `input` (no copy) or into the decoder's buffer.
  DecodeStatus next(std::span<const std::uint8_t>& input,
                    std::span<const std::uint8_t>& payload) noexcept;

  /// Forgets any partial frame and a sticky error (new connection).
  void reset() noexcept;

  [[nodiscard]] std::size_t maxFrameBytes() const noexcept { return buffer_.size(); }
  /// Bytes of a partial frame held (0 at a frame boundary).
  [[nodiscard]] std::size_t pendingBytes() const noexcept;

 private:
  enum class Stage { kLength, kPayload, kFailed };
  std::vector<std::uint8_t> buffer_;  // max_frame_bytes, allocated once
  Stage stage_ = Stage::kLength;
  DecodeStatus failure_ = DecodeStatus::kNeedMore;
  std::uint64_t length_ = 0;
  unsigned length_shift_ = 0;
  std::size_t length_bytes_ = 0;
  std::size_t filled_ = 0;
};

}  // namespace tt::wire
