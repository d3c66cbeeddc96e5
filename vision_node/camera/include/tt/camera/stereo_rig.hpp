// The calibrated stereo pair and its YAML form (config/cameras.yaml).
//
// File layout (every key required, unknown keys rejected):
//   cameras:
//     left:  {width, height, fx, fy, cx, cy, distortion: [k1, k2, p1, p2, k3],
//             rotation: [9 numbers, row-major R], translation: [tx, ty, tz]}
//     right: {...}
// where p_camera = R p_world + t (metres). Instead of rotation/translation a
// camera may give `position` and `look_at` (world points) for hand-written rigs.
#pragma once

#include <string>

#include "tt/camera/camera_model.hpp"

namespace tt::config {
class Reader;
}

namespace tt::camera {

enum class Side : int { kLeft = 0, kRight = 1 };

inline const char* sideName(Side side) noexcept {
  return side == Side::kLeft ? "left" : "right";
}

struct StereoRig {
  CameraModel left;
  CameraModel right;

  [[nodiscard]] const CameraModel& camera(Side side) const noexcept {
    return side == Side::kLeft ? left : right;
  }
  /// Distance between the optical centres, metres.
  [[nodiscard]] double baseline() const noexcept {
    return (left.centreInWorld() - right.centreInWorld()).norm();
  }
};

/// Reads one camera mapping; errors name file, key and value.
CameraModel readCamera(const config::Reader& camera);
/// Reads the `cameras` mapping of a document (does not call finish()).
StereoRig readStereoRig(const config::Reader& root);
/// Loads a whole cameras.yaml file and rejects unknown keys.
StereoRig loadStereoRig(const std::string& path);

/// YAML text of the rig in the rotation/translation form, full precision, so
/// loadStereoRig(saveStereoRig(...)) reproduces it. `comment` (may be empty)
/// is written as a leading comment block (e.g. calibration RMS, date).
std::string stereoRigToYaml(const StereoRig& rig, const std::string& comment = {});
/// Writes stereoRigToYaml to `path`; throws std::runtime_error naming the path
/// when it cannot be written.
void saveStereoRig(const StereoRig& rig, const std::string& path, const std::string& comment = {});

}  // namespace tt::camera
