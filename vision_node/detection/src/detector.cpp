#include "tt/detection/detector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tt/detection/subpixel_edge.hpp"

namespace tt::detection {
namespace {

constexpr int kMaxBlobs = 256;

void validate(const DetectorConfig& c) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("detector config: " + what);
  };
  if (c.shape.min_radius_px <= 0.0 || c.shape.max_radius_px <= c.shape.min_radius_px) {
    fail("need 0 < shape.min_radius_px < shape.max_radius_px");
  }
  if (c.acquire_stride < 1 || c.acquire_stride > 8) fail("acquire_stride must be in [1, 8]");
  if (c.edge.rays < 8 || c.edge.rays > 1024) fail("edge.rays must be in [8, 1024]");
  if (c.edge.step_px <= 0.0 || c.edge.step_px > 1.0) fail("edge.step_px must be in (0, 1]");
  if (c.max_width < 16 || c.max_height < 16) fail("max_width and max_height must be >= 16");
  if (c.shape.max_candidates < 1) fail("shape.max_candidates must be >= 1");
}

}  // namespace

const char* toString(Status status) noexcept {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kNotFound:
      return "not found";
    case Status::kFitFailed:
      return "fit failed";
    case Status::kInvalidImage:
      return "invalid image";
  }
  return "unknown";
}

Detector::Detector(const DetectorConfig& config)
    : config_((validate(config), config)),
      classifier_(config.segmentation),
      blobs_(config.max_width * config.max_height, kMaxBlobs),
      mask_(static_cast<std::size_t>(config.max_width) * config.max_height),
      edge_points_(static_cast<std::size_t>(config.edge.rays)),
      weights_(static_cast<std::size_t>(config.edge.rays)),
      residuals_(static_cast<std::size_t>(config.edge.rays)) {
  candidates_.reserve(kMaxBlobs);
}

Status Detector::detect(const cv::Mat& bgr, const RoiHint* hint, Detection& out) noexcept {
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.cols > config_.max_width ||
      bgr.rows > config_.max_height || bgr.cols < 8 || bgr.rows < 8) {
    return Status::kInvalidImage;
  }
  const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
  Status status = Status::kNotFound;
  if (hint != nullptr && std::isfinite(hint->u) && std::isfinite(hint->v) &&
      std::isfinite(hint->search_radius_px) && hint->search_radius_px > 0.0) {
    double r_min = config_.shape.min_radius_px;
    double r_max = config_.shape.max_radius_px;
    if (hint->expected_radius_px > 0.0 && std::isfinite(hint->expected_radius_px)) {
      r_min = std::max(r_min, hint->expected_radius_px * (1.0 - config_.shape.radius_tolerance));
      r_max = std::min(r_max, hint->expected_radius_px * (1.0 + config_.shape.radius_tolerance));
    }
    const double half = std::min(hint->search_radius_px, 4096.0);
    const int x0 = static_cast<int>(std::floor(std::clamp(hint->u - half, -1.0, 1e5)));
    const int y0 = static_cast<int>(std::floor(std::clamp(hint->v - half, -1.0, 1e5)));
    const int x1 = static_cast<int>(std::ceil(std::clamp(hint->u + half, -1.0, 1e5)));
    const int y1 = static_cast<int>(std::ceil(std::clamp(hint->v + half, -1.0, 1e5)));
    const cv::Rect roi = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) & frame;
    if (roi.area() > 0 && r_min < r_max) {
      status = search(bgr, roi, 1, r_min, r_max, hint, out);
      if (status == Status::kOk) {
        out.full_frame = false;
        return status;
      }
    }
    if (!config_.fallback_full_frame) return status;
  }
  status = search(bgr, frame, config_.acquire_stride, config_.shape.min_radius_px,
                  config_.shape.max_radius_px, nullptr, out);
  out.full_frame = true;
  return status;
}

Status Detector::search(const cv::Mat& bgr, const cv::Rect& region, int stride, double r_min,
                        double r_max, const RoiHint* hint, Detection& out) noexcept {
  const int cols = (region.width + stride - 1) / stride;
  const int rows = (region.height + stride - 1) / stride;
  if (classifier_.classify(bgr, region, stride, mask_.data(), cols) == 0) {
    return Status::kNotFound;
  }
  // The mask sees only the ball's saturated core, so the blob test is loose
  // on size; the fitted edge is held to the strict range below.
  const double min_area = 0.25 * std::numbers::pi * r_min * r_min;
  const int min_cells = std::max(1, static_cast<int>(min_area / (stride * stride)));
  const auto blobs = blobs_.find(mask_.data(), cols, rows, region.x, region.y, stride, min_cells);
  candidates_.clear();
  for (const Blob& b : blobs) {
    const double r_eq = std::sqrt(b.area_px / std::numbers::pi);
    if (r_eq < 0.5 * r_min || r_eq > 1.5 * r_max) continue;
    const double tr = b.cxx + b.cyy;
    const double det = b.cxx * b.cyy - b.cxy * b.cxy;
    const double disc = std::sqrt(std::max(tr * tr / 4.0 - det, 0.0));
    const double l1 = tr / 2.0 + disc;
    const double l2 = tr / 2.0 - disc;
    if (!(l2 > 0.0)) continue;
    const double axis_ratio = std::sqrt(l2 / l1);
    const double fill = b.area_px / (4.0 * std::numbers::pi * std::sqrt(l1 * l2));
    if (axis_ratio < config_.shape.min_axis_ratio) continue;
    if (fill < config_.shape.min_fill || fill > 1.0 / config_.shape.min_fill) continue;
    double score = axis_ratio * std::min(fill, 1.0 / fill);
    if (hint != nullptr) {
      const double d2 = (b.cx - hint->u) * (b.cx - hint->u) + (b.cy - hint->v) * (b.cy - hint->v);
      const double s = 0.5 * hint->search_radius_px;
      score *= std::exp(-d2 / (2.0 * s * s));
    }
    candidates_.push_back({b, score});
  }
  out.candidates = static_cast<int>(candidates_.size());
  if (candidates_.empty()) return Status::kNotFound;
  const auto take = std::min<std::size_t>(candidates_.size(),
                                          static_cast<std::size_t>(config_.shape.max_candidates));
  std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(take),
                    candidates_.end(),
                    [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  for (std::size_t i = 0; i < take; ++i) {
    if (refine(bgr, candidates_[i].blob, out)) {
      if (out.radius_px >= r_min && out.radius_px <= r_max) return Status::kOk;
    }
  }
  return Status::kFitFailed;
}

bool Detector::refine(const cv::Mat& bgr, const Blob& blob, Detection& out) noexcept {
  const double r0 = std::sqrt(blob.area_px / std::numbers::pi);
  Eigen::Vector2d centre(blob.cx, blob.cy);
  double radius = r0;
  GeometricFitOptions options;
  options.max_iterations = config_.fit.max_iterations;
  options.tukey_c = config_.fit.tukey_c;
  GeometricFitResult fit;
  bool have_fit = false;
  // Two passes: the second casts its rays from the fitted centre, so every
  // ray crosses the edge near-perpendicularly with well-placed levels.
  for (int pass = 0; pass < 2; ++pass) {
    const int n =
        findSubpixelEdge(bgr, classifier_, centre, radius, config_.edge, pass > 0, edge_points_);
    if (n < config_.edge.min_points) return false;
    const std::span<const Eigen::Vector2d> points(edge_points_.data(), static_cast<std::size_t>(n));
    Ellipse start = have_fit ? fit.ellipse : Ellipse::circle(centre, radius);
    if (!have_fit) {
      Ellipse algebraic;
      if (fitEllipseAlgebraic(points, algebraic) == FitStatus::kOk &&
          (algebraic.centre - centre).norm() < r0 && algebraic.semiMinor() > 0.3 * r0 &&
          algebraic.semiMajor() < 3.0 * r0) {
        start = algebraic;
      }
    }
    if (refineEllipseGeometric(points, start, options, weights_, residuals_, fit) !=
        FitStatus::kOk) {
      return false;
    }
    have_fit = true;
    centre = fit.ellipse.centre;
    radius = std::sqrt(fit.ellipse.semiMajor() * fit.ellipse.semiMinor());
    if (!(radius > 0.3 * r0 && radius < 3.0 * r0) ||
        (centre - Eigen::Vector2d(blob.cx, blob.cy)).norm() > 1.5 * r0 + 2.0) {
      return false;
    }
    out.edge_points = n;
  }
  const double major = fit.ellipse.semiMajor();
  const double minor = fit.ellipse.semiMinor();
  if (fit.rms_px > config_.fit.max_rms_px ||
      fit.inliers < config_.fit.min_inlier_fraction * config_.edge.rays ||
      minor < config_.shape.min_axis_ratio * major) {
    return false;
  }
  // The fitted disc's core must be ball-coloured: rejects edge-consistent
  // rings of texture (noise, clutter) around a non-ball centre.
  const double core = 0.7 * minor;
  int inside = 0, ball = 0;
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x() - core)));
  const int x1 = std::min(bgr.cols - 1, static_cast<int>(std::ceil(centre.x() + core)));
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y() - core)));
  const int y1 = std::min(bgr.rows - 1, static_cast<int>(std::ceil(centre.y() + core)));
  for (int y = y0; y <= y1; ++y) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      const double dx = x - centre.x(), dy = y - centre.y();
      if (dx * dx + dy * dy > core * core) continue;
      ++inside;
      const std::uint8_t* p = row + static_cast<std::ptrdiff_t>(3) * x;
      ball += classifier_.isBall(p[0], p[1], p[2]) ? 1 : 0;
    }
  }
  if (inside == 0 || ball < config_.fit.min_core_fill * inside) return false;
  out.u = centre.x();
  out.v = centre.y();
  out.covariance = fit.centre_covariance;
  out.radius_px = radius;
  out.semi_major_px = major;
  out.semi_minor_px = minor;
  out.angle_rad = fit.ellipse.angle();
  out.fit_rms_px = fit.rms_px;
  out.inliers = fit.inliers;
  return true;
}

}  // namespace tt::detection
