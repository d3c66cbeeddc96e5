// HSV histograms of ball pixels and the thresholds they suggest.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>

#include "tt/detection/detector_config.hpp"

namespace tt::tune_hsv {

struct HsvHistogram {
  std::array<double, 180> hue{};
  std::array<double, 256> sat{};
  std::array<double, 256> val{};
  double pixels = 0.0;

  /// Adds the pixels of `bgr` within `radius` of (u, v).
  void addDisc(const cv::Mat& bgr, double u, double v, double radius);
};

/// Value below which `fraction` of the histogram lies.
int percentile(const double* bins, int n, double fraction);

/// Thresholds covering the 0.5 .. 99.5 % range of the ball pixels with margins.
detection::SegmentationConfig suggest(const HsvHistogram& h,
                                      const detection::SegmentationConfig& current);

/// Writes the three histograms as a PNG through gnuplot; false (with a
/// message in `error`) when gnuplot fails.
bool plotPng(const HsvHistogram& h, const detection::SegmentationConfig& suggested,
             const std::string& png_path, std::string& error);

}  // namespace tt::tune_hsv
