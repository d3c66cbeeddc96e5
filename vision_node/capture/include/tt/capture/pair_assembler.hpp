// Assembles stereo pairs from single frames arriving in any order, by trigger
// frame id or by capture time within a tolerance. Frames that can no longer
// be paired (their partner was lost) are dropped and counted as unpaired;
// frames older than the last emitted pair are dropped and counted as late.
//
// Allocation-free after construction: images move between the caller, the
// pending slots and the output pair by swapping cv::Mat buffers, so a caller
// that reuses its Frame and StereoPair circulates the same few buffers.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tt/capture/frame_source.hpp"

namespace tt::capture {

enum class PairingMode { kFrameId, kTimestamp };

struct PairingSettings {
  PairingMode mode = PairingMode::kTimestamp;
  /// Largest |t_left - t_right| of one pair (timestamp mode). Hardware-triggered
  /// cameras agree within microseconds; half a frame period (4 ms) is the
  /// upper bound that still cannot pair neighbouring triggers.
  Nanos tolerance = fromMillis(1.0);
  /// Frames kept waiting per camera; the oldest is dropped beyond this.
  std::size_t max_pending = 4;
};

struct PairingStats {
  std::uint64_t frames_in = 0;
  std::uint64_t pairs = 0;
  std::array<std::uint64_t, 2> unpaired{0, 0};  ///< per side: partner never came
  std::array<std::uint64_t, 2> late{0, 0};      ///< per side: arrived after a newer pair
};

struct StereoPair {
  Frame left;
  Frame right;
  /// Mean of the two capture times.
  Nanos capture_time = 0;
  /// The left frame's id.
  std::uint64_t frame_id = 0;
};

class PairAssembler {
 public:
  /// Throws std::invalid_argument for a negative tolerance or max_pending 0.
  explicit PairAssembler(const PairingSettings& settings);

  /// Takes `frame` (its image buffer is swapped for a spare one). Returns true
  /// when this completed a pair, which is then in `pair` (its previous buffers
  /// are recycled).
  bool push(Frame& frame, StereoPair& pair) noexcept;
  /// Counts every frame still waiting as unpaired (end of stream).
  void flush() noexcept;

  [[nodiscard]] const PairingStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const PairingSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] std::size_t pending(camera::Side side) const noexcept {
    return queues_[static_cast<int>(side)].size;
  }

 private:
  struct Queue {
    std::vector<Frame> slots;  // ring buffer, capacity max_pending
    std::size_t head = 0;      // oldest
    std::size_t size = 0;
    Frame& at(std::size_t i) noexcept { return slots[(head + i) % slots.size()]; }
    void popFront() noexcept {
      head = (head + 1) % slots.size();
      --size;
    }
  };

  [[nodiscard]] bool matches(const Frame& a, const Frame& b) const noexcept;
  [[nodiscard]] bool isLate(const Frame& frame) const noexcept;
  void emit(Frame& left, Frame& right, StereoPair& pair) noexcept;

  PairingSettings settings_;
  PairingStats stats_;
  std::array<Queue, 2> queues_;
  bool have_last_ = false;
  std::uint64_t last_id_ = 0;
  Nanos last_time_ = 0;
};

}  // namespace tt::capture
