#include "tt/synthetic_stereo/ball_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tt::synthetic_stereo {

BallPath::BallPath(std::vector<PathSample> samples) : samples_(std::move(samples)) {
  if (samples_.size() < 2) {
    throw std::invalid_argument("a ball path needs at least 2 samples, got " +
                                std::to_string(samples_.size()));
  }
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (!std::isfinite(samples_[i].t) || !samples_[i].position.allFinite()) {
      throw std::invalid_argument("ball path sample " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && !(samples_[i].t > samples_[i - 1].t)) {
      throw std::invalid_argument("ball path times must strictly increase (sample " +
                                  std::to_string(i) + ")");
    }
  }
}

bool BallPath::positionAt(double t, Eigen::Vector3d& position) const noexcept {
  if (!(t >= startTime() && t <= endTime())) {
    return false;
  }
  const auto upper =
      std::upper_bound(samples_.begin(), samples_.end(), t,
                       [](double value, const PathSample& s) { return value < s.t; });
  if (upper == samples_.end()) {
    position = samples_.back().position;
    return true;
  }
  const PathSample& b = *upper;
  const PathSample& a = *(upper - 1);
  const double w = (t - a.t) / (b.t - a.t);
  position = (1.0 - w) * a.position + w * b.position;
  return true;
}

}  // namespace tt::synthetic_stereo
