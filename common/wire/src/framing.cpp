#include "tt/wire/framing.hpp"

#include <google/protobuf/message_lite.h>

#include <algorithm>
#include <cstring>

namespace tt::wire {

std::size_t writeVarint(std::uint64_t value, std::uint8_t* out) noexcept {
  std::size_t n = 0;
  while (value >= 0x80) {
    out[n++] = static_cast<std::uint8_t>(value | 0x80);
    value >>= 7;
  }
  out[n++] = static_cast<std::uint8_t>(value);
  return n;
}

std::size_t encodeFrame(const google::protobuf::MessageLite& message, std::uint8_t* out,
                        std::size_t capacity, std::size_t max_frame_bytes) noexcept {
  const std::size_t size = message.ByteSizeLong();
  if (size > max_frame_bytes) return 0;
  std::uint8_t prefix[10];
  const std::size_t prefix_len = writeVarint(size, prefix);
  if (prefix_len + size > capacity) return 0;
  std::memcpy(out, prefix, prefix_len);
  if (!message.SerializeWithCachedSizesToArray(out + prefix_len) && size > 0) return 0;
  return prefix_len + size;
}

bool appendFrame(const google::protobuf::MessageLite& message, std::vector<std::uint8_t>& out,
                 std::size_t max_frame_bytes) {
  const std::size_t size = message.ByteSizeLong();
  if (size > max_frame_bytes) return false;
  const std::size_t old = out.size();
  out.resize(old + kMaxLengthPrefixBytes + size);
  const std::size_t n = encodeFrame(message, out.data() + old, out.size() - old, max_frame_bytes);
  out.resize(old + n);
  return n > 0;
}

const char* toString(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kFrame:
      return "frame";
    case DecodeStatus::kNeedMore:
      return "need more";
    case DecodeStatus::kOversize:
      return "frame over the maximum size";
    case DecodeStatus::kBadLengthPrefix:
      return "malformed length prefix";
  }
  return "?";
}

FrameDecoder::FrameDecoder(std::size_t max_frame_bytes) : buffer_(max_frame_bytes) {}

void FrameDecoder::reset() noexcept {
  stage_ = Stage::kLength;
  failure_ = DecodeStatus::kNeedMore;
  length_ = 0;
  length_shift_ = 0;
  length_bytes_ = 0;
  filled_ = 0;
}

std::size_t FrameDecoder::pendingBytes() const noexcept {
  return stage_ == Stage::kPayload ? length_bytes_ + filled_ : length_bytes_;
}

DecodeStatus FrameDecoder::next(std::span<const std::uint8_t>& input,
                                std::span<const std::uint8_t>& payload) noexcept {
  payload = {};
  while (true) {
    switch (stage_) {
      case Stage::kFailed:
        return failure_;
      case Stage::kLength: {
        if (input.empty()) return DecodeStatus::kNeedMore;
        const std::uint8_t byte = input.front();
        input = input.subspan(1);
        ++length_bytes_;
        length_ |= static_cast<std::uint64_t>(byte & 0x7F) << length_shift_;
        length_shift_ += 7;
        if (byte & 0x80) {
          if (length_bytes_ >= kMaxLengthPrefixBytes) {
            stage_ = Stage::kFailed;
            failure_ = DecodeStatus::kBadLengthPrefix;
          }
          continue;
        }
        if (length_ > buffer_.size()) {
          stage_ = Stage::kFailed;
          failure_ = DecodeStatus::kOversize;
          continue;
        }
        stage_ = Stage::kPayload;
        filled_ = 0;
        break;
      }
      case Stage::kPayload:
        break;
    }
    // Stage::kPayload
    const auto length = static_cast<std::size_t>(length_);
    if (filled_ == 0 && input.size() >= length) {
      // Whole payload contiguous in the input: hand it out without copying.
      payload = input.first(length);
      input = input.subspan(length);
    } else {
      const std::size_t take = std::min(length - filled_, input.size());
      std::memcpy(buffer_.data() + filled_, input.data(), take);
      filled_ += take;
      input = input.subspan(take);
      if (filled_ < length) return DecodeStatus::kNeedMore;
      payload = std::span<const std::uint8_t>(buffer_.data(), length);
    }
    stage_ = Stage::kLength;
    length_ = 0;
    length_shift_ = 0;
    length_bytes_ = 0;
    filled_ = 0;
    return DecodeStatus::kFrame;
  }
}

}  // namespace tt::wire
