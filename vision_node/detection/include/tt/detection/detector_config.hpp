// Detector parameters (config/vision.yaml, mapping "detector"). Units: pixels
// and 8-bit digital numbers (DN); hue in OpenCV's 8-bit scale [0, 180).
#pragma once

#include <array>
#include <string>

#include "tt/core/config.hpp"

namespace tt::detection {

/// The segmentation domains whose intersection is the ball mask (paper 4.2).
/// A pixel belongs to the ball only if it passes every enabled domain.
struct SegmentationConfig {
  /// Enhancement in RGB before everything else: per-channel gain (white
  /// balance / exposure), applied as b' = min(255, gain_b * b) etc.
  std::array<double, 3> gain_bgr{1.0, 1.0, 1.0};
  /// Hue domain; hue_min > hue_max means the range wraps through 0 (red).
  bool use_hue = true;
  int hue_min = 5;
  int hue_max = 25;
  /// Saturation and value domains.
  int sat_min = 120;
  int sat_max = 255;
  int val_min = 90;
  int val_max = 255;
  /// Contrast domain: the linear edge signal w . (b, g, r) must reach
  /// signal_min. For an orange ball w = (-1, 0, 1) (red minus blue); for a
  /// white ball (1/3, 1/3, 1/3). The same signal is used for the subpixel
  /// edge, and it is linear so optical blur keeps the edge symmetric.
  std::array<double, 3> signal_weights_bgr{-1.0, 0.0, 1.0};
  double signal_min = 60.0;
};

/// Area of interest chosen by shape.
struct ShapeConfig {
  /// Ball radius range in pixels over the working depth range.
  double min_radius_px = 3.0;
  double max_radius_px = 30.0;
  /// With a hint that gives an expected radius, accept r_expected*(1 +- tol).
  double radius_tolerance = 0.4;
  /// sqrt(minor/major eigenvalue of the blob's second moments); motion
  /// blur elongates the ball, so not 1.
  double min_axis_ratio = 0.45;
  /// Area over the area of the moment-equivalent ellipse; 1 for a filled
  /// ellipse, lower for rings, crescents and ragged clutter.
  double min_fill = 0.75;
  /// Candidates refined per frame, best shape score first.
  int max_candidates = 4;
};

struct EdgeConfig {
  int rays = 64;
  double step_px = 0.25;
  /// Inside level minus outside level along a ray, DN of the edge signal.
  double min_contrast = 25.0;
  /// Second pass: per-ray levels sampled this far inside / outside the rim
  /// of the first fit (px); <= 0 keeps the first pass's levels.
  double rim_offset_px = 1.5;
  /// Edge points needed for a fit.
  int min_points = 16;
};

struct FitConfig {
  int max_iterations = 20;
  double tukey_c = 4.685;
  /// Rejects a fit whose inlier RMS Sampson distance exceeds this (px).
  double max_rms_px = 0.6;
  /// Fraction of rays that must end as inliers.
  double min_inlier_fraction = 0.5;
  /// Share of the pixels within 0.7 of the fitted minor radius that must pass
  /// the segmentation (the ball's core is ball-coloured).
  double min_core_fill = 0.5;
};

struct DetectorConfig {
  SegmentationConfig segmentation;
  ShapeConfig shape;
  EdgeConfig edge;
  FitConfig fit;
  /// Subsampling of the full-frame acquisition search (1 = every pixel).
  int acquire_stride = 2;
  /// With a hint, fall back to a full-frame search if the ball is not in the ROI.
  bool fallback_full_frame = true;
  /// Largest frame the preallocated buffers accept.
  int max_width = 1280;
  int max_height = 1024;
};

/// Reads the "detector" mapping (keys as in config/vision.yaml); throws
/// tt::config::ConfigError naming file, key and value.
DetectorConfig readDetectorConfig(const tt::config::Reader& detector);

/// Loads `path` and reads its "detector" mapping, rejecting unknown keys inside
/// it (other top-level sections, e.g. "stereo", belong to other readers).
DetectorConfig loadDetectorConfig(const std::string& path);

}  // namespace tt::detection
