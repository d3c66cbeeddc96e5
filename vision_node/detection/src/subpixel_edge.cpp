#include "tt/detection/subpixel_edge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tt::detection {

bool sampleSignal(const cv::Mat& bgr, const ColorClassifier& classifier, double x, double y,
                  float& value) noexcept {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const int x0 = static_cast<int>(fx);
  const int y0 = static_cast<int>(fy);
  if (x0 < 0 || y0 < 0 || x0 + 1 >= bgr.cols || y0 + 1 >= bgr.rows) return false;
  const auto ax = static_cast<float>(x - fx);
  const auto ay = static_cast<float>(y - fy);
  const std::ptrdiff_t column = static_cast<std::ptrdiff_t>(3) * x0;
  const std::uint8_t* r0 = bgr.ptr<std::uint8_t>(y0) + column;
  const std::uint8_t* r1 = bgr.ptr<std::uint8_t>(y0 + 1) + column;
  const auto s = [&](const std::uint8_t* p) {
    return classifier.signal(static_cast<float>(p[0]), static_cast<float>(p[1]),
                             static_cast<float>(p[2]));
  };
  const float top = s(r0) + ax * (s(r0 + 3) - s(r0));
  const float bottom = s(r1) + ax * (s(r1 + 3) - s(r1));
  value = top + ay * (bottom - top);
  return true;
}

int findSubpixelEdge(const cv::Mat& bgr, const ColorClassifier& classifier,
                     const Eigen::Vector2d& centre, double radius, const EdgeConfig& config,
                     bool rim_levels, std::span<Eigen::Vector2d> out) noexcept {
  const int rays = std::min(config.rays, static_cast<int>(out.size()));
  const double step = config.step_px;
  const bool rim = rim_levels && config.rim_offset_px > 0.0;
  const double w = config.rim_offset_px;
  const double t_inner = rim ? std::max(radius - w, 0.3 * radius) : 0.6 * radius;
  const double t_outer = rim ? radius + w : 1.6 * radius + 2.0;
  int found = 0;
  for (int k = 0; k < rays; ++k) {
    const double angle = 2.0 * std::numbers::pi * (k + 0.5) / rays;
    const double dx = std::cos(angle);
    const double dy = std::sin(angle);
    const auto at = [&](double t, float& v) {
      return sampleSignal(bgr, classifier, centre.x() + t * dx, centre.y() + t * dy, v);
    };
    // This ray's inside level (mean over the inner part, robust to shading
    // across the ball) and background level (beyond the edge).
    float inside = 0.0F;
    int inside_n = 0;
    float out_a = 0.0F;
    float out_b = 0.0F;
    if (rim) {
      float a = 0.0F;
      float b = 0.0F;
      if (at(t_inner, a) && at(std::max(t_inner - 0.5, 0.0), b)) {
        inside = 0.5F * (a + b);
        inside_n = 1;
      }
      if (inside_n == 0 || !at(t_outer, out_a) || !at(t_outer + 0.5, out_b)) continue;
    } else {
      for (double t = 0.2 * radius; t <= t_inner; t += std::max(step, 0.2 * radius)) {
        float v = 0.0F;
        if (at(t, v)) {
          inside += v;
          ++inside_n;
        }
      }
      if (inside_n == 0 || !at(t_outer, out_a) || !at(t_outer + 1.0, out_b)) continue;
      inside /= static_cast<float>(inside_n);
    }
    const float outside = 0.5F * (out_a + out_b);
    if (inside - outside < static_cast<float>(config.min_contrast)) continue;
    const float level = 0.5F * (inside + outside);
    float previous = 0.0F;
    if (!at(t_inner, previous)) continue;
    double crossing = -1.0;
    for (double t = t_inner + step; t <= t_outer + 1e-9; t += step) {
      float v = 0.0F;
      if (!at(t, v)) break;
      if (previous >= level && v < level) {
        crossing = t - step + step * (previous - level) / (previous - v);
        break;
      }
      previous = v;
    }
    if (crossing < 0.0) continue;
    out[static_cast<std::size_t>(found++)] = {centre.x() + crossing * dx,
                                              centre.y() + crossing * dy};
  }
  return found;
}

}  // namespace tt::detection
