// Scores 3D ball observations against the synthetic ground truth: accuracy
// (RMS, percentiles, bias), recall on the frames where the ball was plainly
// visible to both cameras, and false observations.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "tt/synthetic_stereo/synthetic_source.hpp"

namespace tt::synthetic_stereo {

struct ObservedPoint {
  std::uint64_t frame_id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct EvaluationSettings {
  /// An observation this far from the true ball counts as a false match.
  double gross_error_m = 0.05;
  /// A frame is "detectable" when, in both delivered images, the whole ball
  /// is inside the image and at least this share of it is not hidden by the
  /// net or the table.
  double min_visible_fraction = 0.9;
};

struct Evaluation {
  std::uint64_t observations = 0;
  std::uint64_t false_observations = 0;  ///< no ball in play, or gross error
  std::uint64_t gross_errors = 0;        ///< ball in play but off by > gross_error_m
  std::uint64_t scored = 0;              ///< observations within gross_error_m
  double rms_m = 0.0;                    ///< over `scored`
  double p50_m = 0.0;
  double p95_m = 0.0;
  double max_m = 0.0;
  Eigen::Vector3d bias_m = Eigen::Vector3d::Zero();  ///< mean error vector
  Eigen::Vector3d rms_axis_m = Eigen::Vector3d::Zero();
  std::uint64_t detectable = 0;
  std::uint64_t detected = 0;         ///< detectable frames with a scored observation
  std::vector<std::uint64_t> missed;  ///< detectable frames without one (diagnostics)
  [[nodiscard]] double recall() const noexcept {
    return detectable > 0 ? static_cast<double>(detected) / static_cast<double>(detectable) : 0.0;
  }
};

/// `observations` in any order, at most one per frame id (later ones ignored).
Evaluation evaluate(const std::vector<FrameTruth>& truth,
                    const std::vector<ObservedPoint>& observations,
                    const EvaluationSettings& settings = {});

/// Writes the truth of a run as CSV (one line per trigger), so a recorded
/// synthetic run can be evaluated on replay; throws std::runtime_error.
void writeTruthCsv(const std::string& path, const std::vector<FrameTruth>& truth);
/// Reads writeTruthCsv's format; throws std::runtime_error naming file and line.
std::vector<FrameTruth> readTruthCsv(const std::string& path);

}  // namespace tt::synthetic_stereo
