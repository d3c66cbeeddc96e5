// Subpixel ball edge: along rays from an approximate centre, the point where
// the (linear, blur-preserving) edge signal crosses the level halfway between
// the ball's inside and that ray's background. An optically blurred disc keeps
// its iso-level contours concentric, so the crossing points lie on a circle
// about the true centre whatever the blur.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <span>

#include "tt/detection/color_classifier.hpp"
#include "tt/detection/detector_config.hpp"

namespace tt::detection {

/// Bilinear edge signal at (x, y) in pixel-centre coordinates; false if the
/// 2x2 neighbourhood leaves the image.
bool sampleSignal(const cv::Mat& bgr, const ColorClassifier& classifier, double x, double y,
                  float& value) noexcept;

/// Writes up to out.size() edge points; returns how many rays gave one.
/// With `rim_levels` (a refined centre and radius), each ray's inside and
/// background levels are sampled config.rim_offset_px either side of the
/// rim instead of over the ball's inner part and well outside it.
int findSubpixelEdge(const cv::Mat& bgr, const ColorClassifier& classifier,
                     const Eigen::Vector2d& centre, double radius, const EdgeConfig& config,
                     bool rim_levels, std::span<Eigen::Vector2d> out) noexcept;

}  // namespace tt::detection
