// Test images of a ball-coloured disc (or ellipse) with a known subpixel
// centre: drawn 8x supersampled with OpenCV and area-averaged down, so edge
// pixels carry their exact coverage; then optional blur and sensor noise.
#pragma once

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace tt::detection::testing {

inline const cv::Scalar kOrange(30, 120, 240);      // BGR
inline const cv::Scalar kBackground(90, 110, 100);  // grey-green

struct DiscSpec {
  double u = 100.0, v = 80.0;  // centre, pixel-centre convention
  double radius = 8.0;
  double blur_sigma = 0.0;   // Gaussian optical blur (px)
  double noise_sigma = 0.0;  // sensor noise per channel (DN)
  unsigned seed = 1;
  cv::Size size{200, 160};
  cv::Scalar colour = kOrange;
  cv::Scalar background = kBackground;
};

/// Draws a filled circle of centre (u, v) and radius r (pixels) onto a k-times
/// supersampled canvas: pixel i covers [i - 0.5, i + 0.5] in image coordinates.
inline void drawSupersampledCircle(cv::Mat& canvas, int k, double u, double v, double r,
                                   const cv::Scalar& colour) {
  constexpr int kShift = 4;
  const double s = 1 << kShift;
  const cv::Point c(static_cast<int>(std::lround(((u + 0.5) * k - 0.5) * s)),
                    static_cast<int>(std::lround(((v + 0.5) * k - 0.5) * s)));
  cv::circle(canvas, c, static_cast<int>(std::lround(r * k * s)), colour, cv::FILLED, cv::LINE_8,
             kShift);
}

inline cv::Mat finishImage(const cv::Mat& canvas, const DiscSpec& spec) {
  cv::Mat small;
  cv::resize(canvas, small, spec.size, 0, 0, cv::INTER_AREA);
  cv::Mat f;
  small.convertTo(f, CV_32FC3);
  if (spec.blur_sigma > 0.0) cv::GaussianBlur(f, f, cv::Size(0, 0), spec.blur_sigma);
  if (spec.noise_sigma > 0.0) {
    cv::Mat noise(f.size(), CV_32FC3);
    cv::RNG rng(spec.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, spec.noise_sigma);
    f += noise;
  }
  cv::Mat out;
  f.convertTo(out, CV_8UC3);  // rounds and saturates
  return out;
}

inline cv::Mat renderDisc(const DiscSpec& spec) {
  constexpr int k = 8;
  cv::Mat canvas(spec.size.height * k, spec.size.width * k, CV_8UC3, spec.background);
  drawSupersampledCircle(canvas, k, spec.u, spec.v, spec.radius, spec.colour);
  return finishImage(canvas, spec);
}

}  // namespace tt::detection::testing
