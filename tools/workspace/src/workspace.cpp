#include "tt/workspace/workspace.hpp"

#include <cmath>
#include <random>

#include "tt/kinematics/forward_kinematics.hpp"

namespace tt::workspace {

double StrokePlaneMap::coveredFraction() const {
  if (facing.empty()) {
    return 0.0;
  }
  std::size_t covered = 0;
  for (const auto n : facing) {
    covered += n > 0 ? 1 : 0;
  }
  return static_cast<double>(covered) / static_cast<double>(facing.size());
}

WorkspaceResult sampleWorkspace(const tt::kinematics::ArmModel& model, const SampleOptions& options,
                                const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  using tt::kinematics::JointVector;
  WorkspaceResult result;
  result.samples.reserve(options.samples);
  StrokePlaneMap& plane = result.plane;
  plane.ny = static_cast<int>(std::ceil((options.y_max - options.y_min) / options.cell));
  plane.nz = static_cast<int>(std::ceil((options.z_max - options.z_min) / options.cell));
  plane.reached.assign(static_cast<std::size_t>(plane.ny) * static_cast<std::size_t>(plane.nz), 0);
  plane.facing.assign(static_cast<std::size_t>(plane.ny) * static_cast<std::size_t>(plane.nz), 0);

  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto& lim = model.limits();
  const double cos_facing = std::cos(options.facing_angle);
  tt::kinematics::KinematicsData data;
  const std::uint64_t step = std::max<std::uint64_t>(1, options.samples / 20);
  for (std::uint64_t k = 0; k < options.samples; ++k) {
    JointVector q;
    for (int i = 0; i < tt::kinematics::kJointCount; ++i) {
      q(i) = lim.lower(i) + unit(rng) * (lim.upper(i) - lim.lower(i));
    }
    tt::kinematics::forwardKinematics(model, q, data);
    const Eigen::Vector3d p = data.racket.translation();
    const Eigen::Vector3d normal = data.racket.linear().col(2);
    // Either rubber may face the opponent (toward -x).
    const bool facing = std::abs(normal.x()) >= cos_facing;
    result.samples.push_back(
        {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), facing});
    if (std::abs(p.x() - options.stroke_plane_x) <= options.plane_band && p.z() >= options.z_min &&
        p.z() < options.z_max && p.y() >= options.y_min && p.y() < options.y_max) {
      const int iy = static_cast<int>((p.y() - options.y_min) / options.cell);
      const int iz = static_cast<int>((p.z() - options.z_min) / options.cell);
      const auto cell = plane.cell(iy, iz);
      ++plane.reached[cell];
      if (facing) {
        ++plane.facing[cell];
      }
    }
    if (progress && (k + 1) % step == 0) {
      progress(k + 1, options.samples);
    }
  }
  return result;
}

}  // namespace tt::workspace
