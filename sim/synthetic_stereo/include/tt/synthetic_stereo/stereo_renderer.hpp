// Renders what each camera of a calibrated rig sees: a static scene (table
// with lines, net mesh, floor, walls, orange-ish distractors) ray-traced once
// through the distorted camera model, then per frame only small regions of
// interest around the moving spheres (ball, skin-coloured blob), supersampled
// in space and over the exposure (motion blur), Lambert + specular shaded,
// occluded by the table and the net, with Gaussian sensor noise.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "tt/camera/stereo_rig.hpp"
#include "tt/synthetic_stereo/ball_path.hpp"
#include "tt/synthetic_stereo/render_settings.hpp"

namespace tt::synthetic_stereo {

/// What one camera saw of the ball in one frame.
struct CameraTruth {
  bool in_view = false;              ///< the whole ball image lies inside the frame
  Eigen::Vector2d centre{0.0, 0.0};  ///< projection of the mid-exposure centre (distorted px)
  double visible_fraction = 0.0;     ///< share of the ball's rays not hidden by table or net
};

class StereoRenderer {
 public:
  /// Ray-traces the static scene of both cameras (a fraction of a second).
  StereoRenderer(const camera::StereoRig& rig, const RenderSettings& settings);

  /// Renders camera `side` for the exposure starting at `exposure_start_s` on
  /// the session axis; `ball` may be null (no ball in play). `image` is
  /// (re)used as 8-bit BGR of the camera's size. Allocation-free once `image`
  /// has the right size.
  void render(camera::Side side, const ScheduledPath* ball, double exposure_start_s, cv::Mat& image,
              CameraTruth& truth) noexcept;

  /// The noise-free static scene of a camera (8-bit BGR).
  [[nodiscard]] const cv::Mat& staticScene(camera::Side side) const noexcept {
    return views_[static_cast<int>(side)].clean;
  }
  /// Centre of the skin-coloured blob at a session time (world, m).
  [[nodiscard]] Eigen::Vector3d blobCentre(double t) const noexcept;
  [[nodiscard]] const RenderSettings& settings() const noexcept { return settings_; }

 private:
  struct Sphere {
    const Eigen::Vector3d* centres = nullptr;  // one per exposure instant
    const bool* valid = nullptr;
    double radius = 0.0;
    Eigen::Vector3f colour;  // BGR, 0..255
    float specular = 0.0F;
  };
  struct View {
    const camera::CameraModel* camera = nullptr;
    std::vector<Eigen::Vector2d> ray_map;  // undistorted normalised coords at pixel corners
    cv::Mat clean;                         // CV_8UC3 noise-free static scene
    cv::Mat clean_float;                   // CV_32FC3 same, for compositing
    std::vector<cv::Mat> noisy;            // pre-noised variants of `clean`
  };

  [[nodiscard]] Eigen::Vector2d normalizedAt(const View& view, double u, double v) const noexcept;
  [[nodiscard]] Eigen::Vector3f traceStatic(const Eigen::Vector3d& origin,
                                            const Eigen::Vector3d& dir) const noexcept;
  [[nodiscard]] double occluderDistance(const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& dir) const noexcept;
  void renderStatic(View& view);
  // Composites every sphere into the rectangle; returns {ball rays hit, ball rays visible}.
  std::array<int, 2> renderRoi(View& view, const cv::Rect& roi, int spatial, int per_ray,
                               cv::Mat& image) noexcept;
  bool sphereRoi(const View& view, const Sphere& sphere, cv::Rect& roi) const noexcept;

  RenderSettings settings_;
  std::array<View, 2> views_;
  int sample_count_;  // exposure instants per frame = spatial^2 * time
  std::vector<Eigen::Vector3d> ball_centres_;
  std::vector<Eigen::Vector3d> blob_centres_;
  std::unique_ptr<bool[]> ball_valid_;
  std::unique_ptr<bool[]> blob_valid_;
  std::array<Sphere, 2> spheres_;  // [0] ball, [1] blob
  int sphere_count_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<float> noise_;
  double blob_phase_[2];
};

}  // namespace tt::synthetic_stereo
