// Per-pixel segmentation: RGB enhancement, HSV conversion and the
// intersection of the hue, saturation, value and contrast domains, done in one
// pass with integer-free-of-division tests where possible (no full-frame HSV
// image is ever built, which is what makes acquisition cheap).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "tt/detection/detector_config.hpp"

namespace tt::detection {

class ColorClassifier {
 public:
  explicit ColorClassifier(const SegmentationConfig& config) noexcept;

  /// True if the enhanced pixel passes every enabled domain.
  [[nodiscard]] bool isBall(std::uint8_t b, std::uint8_t g, std::uint8_t r) const noexcept;

  /// The linear edge signal of a pixel after enhancement (DN).
  [[nodiscard]] float signal(float b, float g, float r) const noexcept {
    return wb_ * b + wg_ * g + wr_ * r;
  }

  /// Classifies `region` of `bgr` on a grid of `stride`, writing one byte per
  /// grid cell (1 ball, 0 not) into `mask` row-major with `mask_cols` columns.
  /// Returns the number of ball cells.
  int classify(const cv::Mat& bgr, const cv::Rect& region, int stride, std::uint8_t* mask,
               int mask_cols) const noexcept;

 private:
  SegmentationConfig config_;
  float gain_b_, gain_g_, gain_r_;
  float wb_, wg_, wr_;  // edge signal weights with the gains folded in
};

}  // namespace tt::detection
