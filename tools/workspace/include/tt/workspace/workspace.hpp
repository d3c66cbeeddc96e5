// Workspace analysis of the arm: uniform samples of joint space within the
// limits, the racket positions they reach in world, and a map of the stroke
// plane x = x_s above the table marking cells the racket reaches with its face
// toward the opponent (face normal within `facing_angle` of -x, either side).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "tt/kinematics/arm_model.hpp"

namespace tt::workspace {

struct SampleOptions {
  std::uint64_t samples = 200000;
  std::uint32_t seed = 1;
  double stroke_plane_x = 1.25;        ///< m (paper, section 5)
  double plane_band = 0.025;           ///< m, half thickness of the plane slab
  double cell = 0.05;                  ///< m, stroke-plane map resolution
  double y_min = -1.0, y_max = 1.4;    ///< m, map extent across the table
  double z_min = 0.0, z_max = 1.0;     ///< m, above the table top
  double facing_angle = 0.7853981634;  ///< rad (45 deg)
};

struct RacketSample {
  float x, y, z;
  bool facing;  ///< face normal within facing_angle of the opponent direction
};

struct StrokePlaneMap {
  int ny = 0, nz = 0;
  std::vector<std::uint32_t> reached;            ///< samples per cell (ny * nz, row = z)
  std::vector<std::uint32_t> facing;             ///< of which facing the opponent
  [[nodiscard]] double coveredFraction() const;  ///< cells with a facing sample / all cells
  /// The index of cell (iy, iz) in `reached` and `facing`.
  [[nodiscard]] std::size_t cell(int iy, int iz) const noexcept {
    return static_cast<std::size_t>(iz) * static_cast<std::size_t>(ny) +
           static_cast<std::size_t>(iy);
  }
};

struct WorkspaceResult {
  std::vector<RacketSample> samples;
  StrokePlaneMap plane;
};

/// Samples the workspace; `progress(done, total)` is called about every 5%.
WorkspaceResult sampleWorkspace(const tt::kinematics::ArmModel& model, const SampleOptions& options,
                                const std::function<void(std::uint64_t, std::uint64_t)>& progress);

}  // namespace tt::workspace
