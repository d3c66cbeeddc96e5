#include "tt/detection/color_classifier.hpp"

#include <algorithm>

namespace tt::detection {

ColorClassifier::ColorClassifier(const SegmentationConfig& config) noexcept
    : config_(config),
      gain_b_(static_cast<float>(config.gain_bgr[0])),
      gain_g_(static_cast<float>(config.gain_bgr[1])),
      gain_r_(static_cast<float>(config.gain_bgr[2])),
      wb_(static_cast<float>(config.signal_weights_bgr[0])),
      wg_(static_cast<float>(config.signal_weights_bgr[1])),
      wr_(static_cast<float>(config.signal_weights_bgr[2])) {}

bool ColorClassifier::isBall(std::uint8_t b8, std::uint8_t g8, std::uint8_t r8) const noexcept {
  const float b = std::min(255.0F, gain_b_ * static_cast<float>(b8));
  const float g = std::min(255.0F, gain_g_ * static_cast<float>(g8));
  const float r = std::min(255.0F, gain_r_ * static_cast<float>(r8));
  // Contrast domain first: it is the cheapest and rejects most of a frame.
  if (signal(b, g, r) < static_cast<float>(config_.signal_min)) return false;
  const float v = std::max({b, g, r});
  const float lo = std::min({b, g, r});
  if (v < static_cast<float>(config_.val_min) || v > static_cast<float>(config_.val_max)) {
    return false;
  }
  // S = 255 (V - min) / V, compared without dividing.
  const float chroma = v - lo;
  if (chroma * 255.0F < static_cast<float>(config_.sat_min) * v ||
      chroma * 255.0F > static_cast<float>(config_.sat_max) * v) {
    return false;
  }
  if (!config_.use_hue) return true;
  if (chroma <= 0.0F) return false;
  // OpenCV's 8-bit hue: degrees / 2, in [0, 180).
  float h = 0.0F;
  if (v == r) {
    h = 30.0F * (g - b) / chroma;
  } else if (v == g) {
    h = 60.0F + 30.0F * (b - r) / chroma;
  } else {
    h = 120.0F + 30.0F * (r - g) / chroma;
  }
  if (h < 0.0F) h += 180.0F;
  const auto hmin = static_cast<float>(config_.hue_min);
  const auto hmax = static_cast<float>(config_.hue_max);
  if (hmin <= hmax) return h >= hmin && h <= hmax;
  return h >= hmin || h <= hmax;  // wraps through 0
}

int ColorClassifier::classify(const cv::Mat& bgr, const cv::Rect& region, int stride,
                              std::uint8_t* mask, int mask_cols) const noexcept {
  int count = 0;
  int my = 0;
  for (int y = region.y; y < region.y + region.height; y += stride, ++my) {
    const auto* row = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* out = mask + static_cast<std::ptrdiff_t>(my) * mask_cols;
    int mx = 0;
    for (int x = region.x; x < region.x + region.width; x += stride, ++mx) {
      const std::uint8_t* px = row + static_cast<std::ptrdiff_t>(3) * x;
      const bool ball = isBall(px[0], px[1], px[2]);
      out[mx] = ball ? 1 : 0;
      count += ball ? 1 : 0;
    }
  }
  return count;
}

}  // namespace tt::detection
