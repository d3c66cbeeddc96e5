#include "tt/camera/opencv_interop.hpp"

#include <opencv2/calib3d.hpp>
#include <stdexcept>
#include <string>

namespace tt::camera {

cv::Mat cameraMatrixCv(const CameraModel& camera) {
  const auto& k = camera.intrinsics();
  return (cv::Mat_<double>(3, 3) << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0);
}

cv::Mat distCoeffsCv(const CameraModel& camera) {
  const auto& d = camera.distortion();
  return (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
}

cv::Mat rvecCv(const CameraModel& camera) {
  cv::Mat r(3, 3, CV_64F);
  const Eigen::Matrix3d rot = camera.worldToCamera().linear();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r.at<double>(i, j) = rot(i, j);
    }
  }
  cv::Mat rvec;
  cv::Rodrigues(r, rvec);
  return rvec;
}

cv::Mat tvecCv(const CameraModel& camera) {
  const Eigen::Vector3d t = camera.worldToCamera().translation();
  return (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
}

CameraModel cameraFromCv(int width, int height, const cv::Mat& camera_matrix,
                         const cv::Mat& dist_coeffs, const cv::Mat& rotation,
                         const cv::Mat& translation) {
  cv::Mat k;
  camera_matrix.convertTo(k, CV_64F);
  if (k.rows != 3 || k.cols != 3) {
    throw std::invalid_argument("camera matrix must be 3x3");
  }
  cv::Mat d;
  dist_coeffs.convertTo(d, CV_64F);
  d = d.reshape(1, 1);
  if (d.cols < 4) {
    throw std::invalid_argument("need at least 4 distortion coefficients, got " +
                                std::to_string(d.cols));
  }
  for (int i = 5; i < d.cols; ++i) {
    if (d.at<double>(0, i) != 0.0) {
      throw std::invalid_argument("distortion coefficient " + std::to_string(i) +
                                  " is non-zero; only the 5-coefficient model is supported");
    }
  }
  cv::Mat r;
  rotation.convertTo(r, CV_64F);
  if (r.total() == 3) {
    cv::Mat rm;
    cv::Rodrigues(r.reshape(1, 3), rm);
    r = rm;
  }
  if (r.rows != 3 || r.cols != 3) {
    throw std::invalid_argument("rotation must be 3x3 or a 3-element Rodrigues vector");
  }
  cv::Mat t;
  translation.convertTo(t, CV_64F);
  if (t.total() != 3) {
    throw std::invalid_argument("translation must have 3 elements");
  }
  t = t.reshape(1, 3);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      pose.linear()(i, j) = r.at<double>(i, j);
    }
    pose.translation()(i) = t.at<double>(i, 0);
  }
  Intrinsics intrinsics{k.at<double>(0, 0), k.at<double>(1, 1), k.at<double>(0, 2),
                        k.at<double>(1, 2)};
  Distortion distortion{d.at<double>(0, 0), d.at<double>(0, 1), d.at<double>(0, 2),
                        d.at<double>(0, 3), d.cols > 4 ? d.at<double>(0, 4) : 0.0};
  return CameraModel(width, height, intrinsics, distortion, pose);
}

}  // namespace tt::camera
