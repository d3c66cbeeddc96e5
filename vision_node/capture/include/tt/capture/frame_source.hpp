// One interface for every camera source (live V4L2 cameras, recorded
// sequences, the synthetic renderer): a stream of single frames from either
// camera in arrival order. Pairing them is PairAssembler's job.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "tt/camera/stereo_rig.hpp"
#include "tt/core/time.hpp"

namespace tt::capture {

struct Frame {
  camera::Side side = camera::Side::kLeft;
  /// Trigger counter: both cameras of one hardware trigger share the id.
  std::uint64_t frame_id = 0;
  /// Middle of the exposure on the vision host's clock: the instant the
  /// measured ball centre refers to.
  Nanos capture_time = 0;
  /// 8-bit BGR. Sources reuse this buffer when it already has the right size,
  /// so a caller that hands the same Frame back never allocates.
  cv::Mat image;
};

enum class ReadStatus {
  kFrame,        ///< `out` holds a new frame
  kEndOfStream,  ///< no more frames (recorded or synthetic source finished)
  kError,        ///< the source failed; lastError() says why
};

class FrameSource {
 public:
  FrameSource() = default;
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;
  virtual ~FrameSource() = default;

  /// Blocks until the next frame of either camera (or the end). Never throws.
  virtual ReadStatus read(Frame& out) noexcept = 0;
  /// Human-readable reason of the last kError.
  [[nodiscard]] virtual const std::string& lastError() const noexcept = 0;
  [[nodiscard]] virtual std::string description() const = 0;
};

/// Thrown at construction time when a source cannot be opened (missing
/// device, unreadable recording); what() names the device or path.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tt::capture
