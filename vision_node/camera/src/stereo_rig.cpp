#include "tt/camera/stereo_rig.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "tt/core/config.hpp"

namespace tt::camera {
namespace {

Eigen::Vector3d readVector3(const config::Reader& reader, std::string_view key) {
  const std::vector<double> v = reader.getVector<double>(key, 3);
  Eigen::Vector3d out(v[0], v[1], v[2]);
  if (!out.allFinite()) {
    reader.fail(key, "must be finite");
  }
  return out;
}

Eigen::Isometry3d readExtrinsics(const config::Reader& camera) {
  const bool has_matrix = camera.has("rotation") || camera.has("translation");
  const bool has_look_at = camera.has("position") || camera.has("look_at");
  if (has_matrix == has_look_at) {
    camera.fail("rotation",
                "give either rotation + translation or position + look_at (exactly one form)");
  }
  if (has_look_at) {
    const Eigen::Vector3d position = readVector3(camera, "position");
    const Eigen::Vector3d target = readVector3(camera, "look_at");
    try {
      return lookAt(position, target);
    } catch (const std::invalid_argument& e) {
      camera.fail("look_at", e.what());
    }
  }
  const std::vector<double> r = camera.getVector<double>("rotation", 9);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 9; ++i) {
    pose.linear()(i / 3, i % 3) = r[static_cast<std::size_t>(i)];
  }
  const Eigen::Matrix3d rot = pose.linear();
  if (!((rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() < 1e-6) ||
      !(std::abs(rot.determinant() - 1.0) < 1e-6)) {
    camera.fail("rotation", "is not a proper rotation matrix (orthonormal, determinant +1)");
  }
  pose.translation() = readVector3(camera, "translation");
  return pose;
}

void appendCamera(std::string& out, const char* name, const CameraModel& c) {
  const auto& k = c.intrinsics();
  const auto& d = c.distortion();
  const Eigen::Matrix3d r = c.worldToCamera().linear();
  const Eigen::Vector3d t = c.worldToCamera().translation();
  const Eigen::Vector3d centre = c.centreInWorld();
  out += fmt::format("  {}:\n", name);
  out += fmt::format("    # optical centre in world: [{:.4f}, {:.4f}, {:.4f}] m\n", centre.x(),
                     centre.y(), centre.z());
  out += fmt::format("    width: {}\n    height: {}\n", c.width(), c.height());
  out += fmt::format("    fx: {:.17g}\n    fy: {:.17g}\n    cx: {:.17g}\n    cy: {:.17g}\n", k.fx,
                     k.fy, k.cx, k.cy);
  out += fmt::format("    distortion: [{:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}]\n", d.k1, d.k2,
                     d.p1, d.p2, d.k3);
  out += fmt::format(
      "    rotation: [{:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, "
      "{:.17g}]\n",
      r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  out += fmt::format("    translation: [{:.17g}, {:.17g}, {:.17g}]\n", t.x(), t.y(), t.z());
}

}  // namespace

CameraModel readCamera(const config::Reader& camera) {
  const int width = camera.get<int>("width", 16, 16384);
  const int height = camera.get<int>("height", 16, 16384);
  Intrinsics k;
  k.fx = camera.get<double>("fx", 1.0, 1e6);
  k.fy = camera.get<double>("fy", 1.0, 1e6);
  k.cx = camera.get<double>("cx", 0.0, static_cast<double>(width));
  k.cy = camera.get<double>("cy", 0.0, static_cast<double>(height));
  const std::vector<double> dist = camera.getVector<double>("distortion", 5);
  for (double v : dist) {
    if (!std::isfinite(v) || std::abs(v) > 1e3) {
      camera.fail("distortion", "coefficients must be finite and below 1e3 in magnitude");
    }
  }
  const Distortion distortion{dist[0], dist[1], dist[2], dist[3], dist[4]};
  const Eigen::Isometry3d pose = readExtrinsics(camera);
  try {
    return CameraModel(width, height, k, distortion, pose);
  } catch (const std::invalid_argument& e) {
    camera.fail("fx", e.what());
  }
}

StereoRig readStereoRig(const config::Reader& root) {
  const config::Reader cameras = root.child("cameras");
  CameraModel left = readCamera(cameras.child("left"));
  CameraModel right = readCamera(cameras.child("right"));
  StereoRig rig{std::move(left), std::move(right)};
  if (!(rig.baseline() > 1e-3)) {
    cameras.fail("right", "the two cameras share one optical centre (baseline below 1 mm)");
  }
  return rig;
}

StereoRig loadStereoRig(const std::string& path) {
  const config::Reader root = config::Reader::loadFile(path);
  StereoRig rig = readStereoRig(root);
  root.finish();
  return rig;
}

std::string stereoRigToYaml(const StereoRig& rig, const std::string& comment) {
  std::string out;
  std::size_t start = 0;
  while (!comment.empty() && start <= comment.size()) {
    const std::size_t end = comment.find('\n', start);
    const std::string line =
        comment.substr(start, end == std::string::npos ? std::string::npos : end - start);
    out += "# " + line + "\n";
    if (end == std::string::npos) {
      break;
    }
    start = end + 1;
  }
  out += "# p_camera = R p_world + t; R row-major; metres; OpenCV pixel convention.\n";
  out += "cameras:\n";
  appendCamera(out, "left", rig.left);
  appendCamera(out, "right", rig.right);
  return out;
}

void saveStereoRig(const StereoRig& rig, const std::string& path, const std::string& comment) {
  std::ofstream file(path, std::ios::trunc);
  if (!file) {
    throw std::runtime_error("cannot open " + path + " for writing");
  }
  file << stereoRigToYaml(rig, comment);
  file.close();
  if (!file) {
    throw std::runtime_error("failed writing " + path);
  }
}

}  // namespace tt::camera
