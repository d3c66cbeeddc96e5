#include "tt/synthetic_stereo/evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tt::synthetic_stereo {
namespace {

bool detectable(const FrameTruth& t, const EvaluationSettings& s) {
  if (!t.ball_in_play) {
    return false;
  }
  for (std::size_t c = 0; c < 2; ++c) {
    const CameraTruth& cam = t.cameras[c];
    if (!t.delivered[c] || !cam.in_view || cam.visible_fraction < s.min_visible_fraction) {
      return false;
    }
  }
  return true;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) {
    return 0.0;
  }
  std::sort(values.begin(), values.end());
  const double index = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(index));
  const auto hi = std::min(values.size() - 1, lo + 1);
  const double w = index - static_cast<double>(lo);
  return (1.0 - w) * values[lo] + w * values[hi];
}

}  // namespace

Evaluation evaluate(const std::vector<FrameTruth>& truth,
                    const std::vector<ObservedPoint>& observations,
                    const EvaluationSettings& settings) {
  Evaluation e;
  std::vector<char> scored_frame(truth.size(), 0);
  std::vector<char> seen(truth.size(), 0);
  std::vector<double> errors;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  for (const ObservedPoint& o : observations) {
    ++e.observations;
    if (o.frame_id >= truth.size()) {
      ++e.false_observations;
      continue;
    }
    if (seen[o.frame_id] != 0) {
      continue;
    }
    seen[o.frame_id] = 1;
    const FrameTruth& t = truth[o.frame_id];
    if (!t.ball_in_play) {
      ++e.false_observations;
      continue;
    }
    const Eigen::Vector3d error = o.position - t.position;
    if (error.norm() > settings.gross_error_m) {
      ++e.gross_errors;
      ++e.false_observations;
      continue;
    }
    ++e.scored;
    errors.push_back(error.norm());
    sum += error;
    sum_sq += error.cwiseProduct(error);
    e.max_m = std::max(e.max_m, error.norm());
    scored_frame[o.frame_id] = 1;
  }
  if (e.scored > 0) {
    const double n = static_cast<double>(e.scored);
    e.bias_m = sum / n;
    e.rms_axis_m = (sum_sq / n).cwiseSqrt();
    e.rms_m = std::sqrt(sum_sq.sum() / n);
    e.p50_m = percentile(errors, 0.5);
    e.p95_m = percentile(errors, 0.95);
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (detectable(truth[i], settings)) {
      ++e.detectable;
      e.detected += scored_frame[i] != 0 ? 1 : 0;
      if (scored_frame[i] == 0) {
        e.missed.push_back(i);
      }
    }
  }
  return e;
}

void writeTruthCsv(const std::string& path, const std::vector<FrameTruth>& truth) {
  std::ofstream file(path, std::ios::trunc);
  if (!file) {
    throw std::runtime_error("cannot write " + path);
  }
  file << "frame_id,capture_time_ns,session_time_s,in_play,x,y,z,"
          "left_delivered,left_in_view,left_u,left_v,left_visible,"
          "right_delivered,right_in_view,right_u,right_v,right_visible\n";
  for (const FrameTruth& t : truth) {
    file << fmt::format("{},{},{:.9f},{},{:.9f},{:.9f},{:.9f}", t.frame_id, t.capture_time,
                        t.session_time_s, t.ball_in_play ? 1 : 0, t.position.x(), t.position.y(),
                        t.position.z());
    for (std::size_t c = 0; c < 2; ++c) {
      const CameraTruth& cam = t.cameras[c];
      file << fmt::format(",{},{},{:.6f},{:.6f},{:.6f}", t.delivered[c] ? 1 : 0,
                          cam.in_view ? 1 : 0, cam.centre.x(), cam.centre.y(),
                          cam.visible_fraction);
    }
    file << '\n';
  }
  if (!file) {
    throw std::runtime_error("failed writing " + path);
  }
}

std::vector<FrameTruth> readTruthCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw std::runtime_error("cannot open " + path);
  }
  std::string line;
  std::getline(file, line);  // header
  std::vector<FrameTruth> out;
  int number = 1;
  while (std::getline(file, line)) {
    ++number;
    if (line.empty()) {
      continue;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream in(line);
    FrameTruth t;
    int in_play = 0;
    in >> t.frame_id >> t.capture_time >> t.session_time_s >> in_play >> t.position.x() >>
        t.position.y() >> t.position.z();
    t.ball_in_play = in_play != 0;
    for (std::size_t c = 0; c < 2; ++c) {
      int delivered = 0;
      int in_view = 0;
      in >> delivered >> in_view >> t.cameras[c].centre.x() >> t.cameras[c].centre.y() >>
          t.cameras[c].visible_fraction;
      t.delivered[c] = delivered != 0;
      t.cameras[c].in_view = in_view != 0;
    }
    if (!in || t.frame_id != out.size()) {
      throw std::runtime_error(fmt::format("{}:{}: malformed truth line", path, number));
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace tt::synthetic_stereo
