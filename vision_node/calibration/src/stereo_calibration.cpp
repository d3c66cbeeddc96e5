#include "tt/calibration/stereo_calibration.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tt/camera/opencv_interop.hpp"

namespace tt::calibration {
namespace {

std::vector<cv::Point3f> boardPoints(const ChessboardSpec& spec) {
  std::vector<cv::Point3f> pts;
  for (int r = 0; r < spec.inner_corners.height; ++r) {
    for (int c = 0; c < spec.inner_corners.width; ++c) {
      pts.emplace_back(static_cast<float>(c * spec.square_size_m),
                       static_cast<float>(r * spec.square_size_m), 0.0F);
    }
  }
  return pts;
}

}  // namespace

bool findChessboard(const cv::Mat& image, const ChessboardSpec& spec,
                    std::vector<cv::Point2f>& corners) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 1) {
    grey = image;
  } else {
    return false;
  }
  if (grey.depth() != CV_8U || grey.empty()) return false;
  for (int scale = 1; scale <= 2; ++scale) {
    cv::Mat scaled = grey;
    if (scale > 1) cv::resize(grey, scaled, cv::Size(), scale, scale, cv::INTER_LINEAR);
    if (cv::findChessboardCorners(scaled, spec.inner_corners, corners,
                                  cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      for (auto& p : corners) p *= 1.0F / static_cast<float>(scale);
      cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
      return true;
    }
  }
  corners.clear();
  return false;
}

StereoCalibrationResult calibrateStereo(const ChessboardSpec& spec,
                                        const std::vector<std::vector<cv::Point2f>>& left,
                                        const std::vector<std::vector<cv::Point2f>>& right,
                                        cv::Size image_size, const Progress& progress) {
  if (left.size() != right.size()) {
    throw std::invalid_argument("calibrateStereo: left and right corner lists differ in length");
  }
  if (left.size() < 3) {
    throw std::invalid_argument(
        "calibrateStereo: need at least 3 pairs with the board found, got " +
        std::to_string(left.size()));
  }
  const auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const std::vector<std::vector<cv::Point3f>> objects(left.size(), boardPoints(spec));
  double left_rms = 0.0, right_rms = 0.0;
  // Single cameras first (a good start for the joint optimisation), then the
  // stereo pair jointly refining intrinsics and the relative pose.
  cv::Mat k[2], d[2];
  std::vector<cv::Mat> rv, tv;
  say("calibrating the left camera");
  left_rms = cv::calibrateCamera(objects, left, image_size, k[0], d[0], rv, tv);
  say("calibrating the right camera");
  right_rms = cv::calibrateCamera(objects, right, image_size, k[1], d[1], rv, tv);
  say("calibrating the stereo pair");
  cv::Mat r, t, e, f;
  const double rms = cv::stereoCalibrate(
      objects, left, right, k[0], d[0], k[1], d[1], image_size, r, t, e, f,
      cv::CALIB_USE_INTRINSIC_GUESS,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-5));
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  const cv::Mat zero = cv::Mat::zeros(3, 1, CV_64F);
  StereoCalibrationResult result{
      camera::StereoRig{
          camera::cameraFromCv(image_size.width, image_size.height, k[0], d[0], identity, zero),
          camera::cameraFromCv(image_size.width, image_size.height, k[1], d[1], r, t)},
      rms,
      left_rms,
      right_rms,
      0.0,
      static_cast<int>(left.size())};
  result.epipolar_error_px = averageEpipolarError(result.rig, left, right);
  return result;
}

double averageEpipolarError(const camera::StereoRig& rig,
                            const std::vector<std::vector<cv::Point2f>>& left,
                            const std::vector<std::vector<cv::Point2f>>& right) {
  const cv::Mat k[2] = {camera::cameraMatrixCv(rig.left), camera::cameraMatrixCv(rig.right)};
  const cv::Mat d[2] = {camera::distCoeffsCv(rig.left), camera::distCoeffsCv(rig.right)};
  // F of undistorted pixels from the relative pose.
  const Eigen::Isometry3d rel = rig.right.worldToCamera() * rig.left.cameraToWorld();
  const Eigen::Vector3d tr = rel.translation();
  Eigen::Matrix3d tx;
  tx << 0, -tr.z(), tr.y(), tr.z(), 0, -tr.x(), -tr.y(), tr.x(), 0;
  const Eigen::Matrix3d fe = rig.right.intrinsics().matrix().inverse().transpose() * tx *
                             rel.linear() * rig.left.intrinsics().matrix().inverse();
  cv::Mat f(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) f.at<double>(i, j) = fe(i, j);
  }
  double err = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < left.size(); ++i) {
    std::vector<cv::Point2f> und[2];
    std::vector<cv::Vec3f> lines[2];
    const std::vector<cv::Point2f>* pts[2] = {&left[i], &right[i]};
    for (int c = 0; c < 2; ++c) {
      cv::undistortPoints(*pts[c], und[c], k[c], d[c], cv::noArray(), k[c]);
      cv::computeCorrespondEpilines(und[c], c + 1, f, lines[c]);
    }
    for (std::size_t j = 0; j < und[0].size(); ++j) {
      err +=
          std::abs(und[0][j].x * lines[1][j][0] + und[0][j].y * lines[1][j][1] + lines[1][j][2]) +
          std::abs(und[1][j].x * lines[0][j][0] + und[1][j].y * lines[0][j][1] + lines[0][j][2]);
    }
    n += und[0].size();
  }
  return n > 0 ? err / static_cast<double>(n) : 0.0;
}

}  // namespace tt::calibration
