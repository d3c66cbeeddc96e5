#include "tt/world/racket_track.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/world/truth_file.hpp"

namespace tt::world {
namespace {
constexpr const char* kHeader = "t_s,q1,q2,q3,q4,q5,q6,q7";
}

std::vector<JointSample> readJointLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw TruthFileError("cannot read joint log '" + path + "'");
  }
  std::string line;
  if (!std::getline(in, line) || line != kHeader) {
    throw TruthFileError(path + ":1: expected the header '" + std::string(kHeader) + "'");
  }
  std::vector<JointSample> samples;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) {
      continue;
    }
    std::istringstream fields(line);
    std::vector<double> row;
    for (std::string field; std::getline(fields, field, ',');) {
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      if (field.empty() || end != field.c_str() + field.size() || errno != 0 || !std::isfinite(v)) {
        throw TruthFileError(fmt::format("{}:{}: field {} '{}' is not a finite number", path,
                                         number, row.size() + 1, field));
      }
      row.push_back(v);
    }
    if (row.size() != 1 + tt::kinematics::kJointCount) {
      throw TruthFileError(
          fmt::format("{}:{}: {} fields, expected 8 (t_s and 7 joints)", path, number, row.size()));
    }
    JointSample s;
    s.t = row[0];
    for (int i = 0; i < tt::kinematics::kJointCount; ++i) {
      s.q[i] = row[static_cast<std::size_t>(i) + 1];
    }
    if (!samples.empty() && s.t < samples.back().t) {
      throw TruthFileError(fmt::format("{}:{}: time {} is before the previous row's {}", path,
                                       number, s.t, samples.back().t));
    }
    samples.push_back(s);
  }
  return samples;
}

void writeJointLog(const std::string& path, const std::vector<JointSample>& samples) {
  std::ofstream out(path);
  if (!out) {
    throw TruthFileError("cannot write joint log '" + path + "'");
  }
  out << kHeader << '\n';
  for (const auto& s : samples) {
    out << fmt::format("{:.9f}", s.t);
    for (int i = 0; i < tt::kinematics::kJointCount; ++i) {
      out << fmt::format(",{:.9f}", s.q[i]);
    }
    out << '\n';
  }
}

std::vector<RacketSample> racketTrack(const tt::kinematics::ArmModel& arm,
                                      const std::vector<JointSample>& joints) {
  std::vector<RacketSample> track;
  track.reserve(joints.size());
  tt::kinematics::KinematicsData data;
  for (const auto& j : joints) {
    tt::kinematics::forwardKinematics(arm, j.q, data);
    track.push_back({j.t, data.racket});
  }
  return track;
}

std::vector<JointSample> jointWindow(const std::vector<JointSample>& joints, double t_begin,
                                     double t_end) {
  std::vector<JointSample> out;
  for (const auto& j : joints) {
    if (j.t >= t_begin && j.t < t_end) {
      out.push_back(j);
    }
  }
  return out;
}

bool withinReach(const tt::kinematics::ArmModel& arm, const Vec3& point, double margin) noexcept {
  return (point - arm.shoulderInWorld().translation()).norm() <= arm.reach() - margin;
}

}  // namespace tt::world
