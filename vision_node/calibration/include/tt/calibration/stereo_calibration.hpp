// Chessboard stereo calibration with OpenCV, producing tt_camera's StereoRig
// (5-coefficient plumb-bob model). The rig's world frame is the left camera's
// frame until tt_register_table fixes the table's world frame.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tt/camera/stereo_rig.hpp"

namespace tt::calibration {

struct ChessboardSpec {
  cv::Size inner_corners{9, 6};  // columns x rows of inner corners
  double square_size_m = 0.025;
};

/// Finds and refines (cornerSubPix, 11x11) the inner corners in a grey or
/// BGR image, trying 1x and 2x upscaling like OpenCV's stereo_calib sample.
bool findChessboard(const cv::Mat& image, const ChessboardSpec& spec,
                    std::vector<cv::Point2f>& corners);

struct StereoCalibrationResult {
  camera::StereoRig rig;
  double rms_px = 0.0;       // stereoCalibrate's RMS reprojection error
  double left_rms_px = 0.0;  // single-camera calibrations
  double right_rms_px = 0.0;
  /// OpenCV stereo_calib sample's "average epipolar err": per corner, the sum
  /// of its distances to the epipolar lines in both undistorted images,
  /// averaged over corners.
  double epipolar_error_px = 0.0;
  int pairs = 0;
};

using Progress = std::function<void(const std::string&)>;

/// Calibrates from corner lists of the pairs where both boards were found.
/// Throws std::invalid_argument on fewer than 3 pairs or mismatched lists.
StereoCalibrationResult calibrateStereo(const ChessboardSpec& spec,
                                        const std::vector<std::vector<cv::Point2f>>& left,
                                        const std::vector<std::vector<cv::Point2f>>& right,
                                        cv::Size image_size, const Progress& progress = {});

/// The sample's epipolar metric for a calibrated rig on corner lists.
double averageEpipolarError(const camera::StereoRig& rig,
                            const std::vector<std::vector<cv::Point2f>>& left,
                            const std::vector<std::vector<cv::Point2f>>& right);

}  // namespace tt::calibration
