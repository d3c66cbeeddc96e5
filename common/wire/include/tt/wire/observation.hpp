// A ball observation as C++ code sees it (the wire carries tt.v1.BallObservation).
#pragma once

#include <array>
#include <cstdint>

#include "tt/core/time.hpp"

namespace tt::v1 {
class BallObservation;
}

namespace tt::wire {

/// Most cameras one observation can name; vision_node uses two.
inline constexpr std::size_t kMaxCameras = 4;

struct ImageCentre {
  std::uint32_t camera_id = 0;
  double u_px = 0.0;
  double v_px = 0.0;
};

struct Observation {
  std::uint64_t sequence = 0;          ///< strictly increasing per producer session
  Nanos capture_time = 0;              ///< in the clock named by the holder (sender or motion)
  std::array<double, 3> position_m{};  ///< world frame
  std::array<ImageCentre, kMaxCameras> centres{};
  std::uint32_t num_centres = 0;
  double position_sigma_m = 0.0;
  double reprojection_error_px = 0.0;

  friend bool operator==(const Observation& a, const Observation& b) noexcept;
};

/// Fills `out` (cleared first; reuses its storage, so a kept message does not
/// allocate in steady state).
void toProto(const Observation& in, tt::v1::BallObservation& out);
/// Copies at most kMaxCameras centres; returns false if the message named more.
bool fromProto(const tt::v1::BallObservation& in, Observation& out) noexcept;

}  // namespace tt::wire
