// The ball detector of the paper (section 4.2): enhancement, HSV domains and
// their intersection, area of interest chosen by shape, subpixel edge, robust
// ellipse fit, centre with an uncertainty. One Detector per camera; it owns
// all its buffers, so detect() never allocates after construction.
//
//   tt::detection::Detector detector(config);
//   tt::detection::Detection d;
//   RoiHint hint{.u = 320, .v = 240, .search_radius_px = 40, .expected_radius_px = 9};
//   if (detector.detect(frame, &hint, d) == Status::kOk) use(d.u, d.v);
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "tt/detection/blob_finder.hpp"
#include "tt/detection/color_classifier.hpp"
#include "tt/detection/detector_config.hpp"
#include "tt/detection/ellipse_fit.hpp"

namespace tt::detection {

enum class Status : std::uint8_t {
  kOk,
  kNotFound,      // no blob passed the colour and shape tests
  kFitFailed,     // candidates found but none gave a consistent ellipse
  kInvalidImage,  // empty, not CV_8UC3, or larger than the preallocated size
};

const char* toString(Status status) noexcept;

/// Where to look: a predicted image position (distorted pixels) and, if
/// known from the predicted depth, the ball's expected radius.
struct RoiHint {
  double u = 0.0;
  double v = 0.0;
  double search_radius_px = 40.0;
  /// <= 0: unknown, use the configured radius range.
  double expected_radius_px = 0.0;
};

struct Detection {
  /// Ball centre in distorted image pixels (pixel centres at integers).
  double u = 0.0;
  double v = 0.0;
  /// Centre covariance (px^2): [uu, uv; uv, vv].
  Eigen::Matrix2d covariance{Eigen::Matrix2d::Zero()};
  double radius_px = 0.0;  // sqrt(semi-major * semi-minor)
  double semi_major_px = 0.0;
  double semi_minor_px = 0.0;
  double angle_rad = 0.0;
  double fit_rms_px = 0.0;
  int edge_points = 0;
  int inliers = 0;
  int candidates = 0;       // blobs that passed the shape test
  bool full_frame = false;  // found by a full-frame (re)acquisition
};

class Detector {
 public:
  /// Throws std::invalid_argument for inconsistent parameters (start-up only).
  explicit Detector(const DetectorConfig& config);

  /// Finds the ball in `bgr` (CV_8UC3). With a hint, searches the ROI first.
  Status detect(const cv::Mat& bgr, const RoiHint* hint, Detection& out) noexcept;

  [[nodiscard]] const DetectorConfig& config() const noexcept { return config_; }
  [[nodiscard]] const ColorClassifier& classifier() const noexcept { return classifier_; }

 private:
  struct Candidate {
    Blob blob;
    double score = 0.0;
  };
  Status search(const cv::Mat& bgr, const cv::Rect& region, int stride, double r_min, double r_max,
                const RoiHint* hint, Detection& out) noexcept;
  bool refine(const cv::Mat& bgr, const Blob& blob, Detection& out) noexcept;

  DetectorConfig config_;
  ColorClassifier classifier_;
  BlobFinder blobs_;
  std::vector<std::uint8_t> mask_;
  std::vector<Candidate> candidates_;
  std::vector<Eigen::Vector2d> edge_points_;
  std::vector<double> weights_;
  std::vector<double> residuals_;
};

}  // namespace tt::detection
