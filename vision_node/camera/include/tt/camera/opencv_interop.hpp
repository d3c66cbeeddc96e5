// Conversions between CameraModel and OpenCV's calibration types, for the
// calibration tools and for tests that compare with OpenCV.
#pragma once

#include <opencv2/core.hpp>

#include "tt/camera/camera_model.hpp"

namespace tt::camera {

/// 3x3 CV_64F camera matrix.
cv::Mat cameraMatrixCv(const CameraModel& camera);
/// 1x5 CV_64F distortion coefficients (k1, k2, p1, p2, k3).
cv::Mat distCoeffsCv(const CameraModel& camera);
/// Rodrigues rotation vector and translation (3x1 CV_64F) of world -> camera.
cv::Mat rvecCv(const CameraModel& camera);
cv::Mat tvecCv(const CameraModel& camera);
/// Builds a model from OpenCV's K (3x3), distortion (4, 5 or more coefficients;
/// only the first five are used and any further non-zero one is rejected with
/// std::invalid_argument) and R (3x3 or Rodrigues 3x1), t.
CameraModel cameraFromCv(int width, int height, const cv::Mat& camera_matrix,
                         const cv::Mat& dist_coeffs, const cv::Mat& rotation,
                         const cv::Mat& translation);

}  // namespace tt::camera
