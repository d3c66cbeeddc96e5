// Stereo calibration on OpenCV's own sample images (package opencv-doc):
// OpenCV's stereo_calib sample reports RMS 0.634 px and average epipolar
// error 0.445 px on the 13 pairs it detects; ours must be no worse.
#include "tt/calibration/stereo_calibration.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "tt/camera/stereo_rig.hpp"
#include "tt/core/config.hpp"

namespace tt::calibration {
namespace {

const std::filesystem::path kData = "/usr/share/doc/opencv-doc/examples/data";

cv::Mat readImage(const std::filesystem::path& base) {
  // Debian may ship the images compressed; only plain .jpg is read here.
  if (std::filesystem::exists(base)) return cv::imread(base.string(), cv::IMREAD_GRAYSCALE);
  return {};
}

TEST(StereoCalibration, OpenCvSampleImagesNoWorseThanStereoCalibSample) {
  if (!std::filesystem::exists(kData / "left01.jpg")) {
    GTEST_SKIP() << "opencv-doc sample images not installed at " << kData;
  }
  ChessboardSpec spec;
  spec.inner_corners = {9, 6};
  spec.square_size_m = 1.0;  // as the sample
  std::vector<std::vector<cv::Point2f>> left, right;
  cv::Size size;
  int tried = 0;
  for (int i = 1; i <= 14; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%02d.jpg", i);
    const cv::Mat l = readImage(kData / (std::string("left") + name));
    const cv::Mat r = readImage(kData / (std::string("right") + name));
    if (l.empty() || r.empty()) continue;
    ++tried;
    size = l.size();
    std::vector<cv::Point2f> cl, cr;
    if (findChessboard(l, spec, cl) && findChessboard(r, spec, cr)) {
      left.push_back(cl);
      right.push_back(cr);
    }
  }
  ASSERT_EQ(tried, 13);
  ASSERT_EQ(left.size(), 13U);
  const StereoCalibrationResult result = calibrateStereo(spec, left, right, size);
  std::printf(
      "pairs %d: stereo RMS %.4f px (left %.4f, right %.4f), average epipolar error %.4f px\n",
      result.pairs, result.rms_px, result.left_rms_px, result.right_rms_px,
      result.epipolar_error_px);
  EXPECT_LE(result.rms_px, 0.634);
  EXPECT_LE(result.epipolar_error_px, 0.445);
  // The baseline of the sample rig is about 3.3 squares (the cameras are a
  // few centimetres apart); the right camera is to the +x of the left.
  EXPECT_GT(result.rig.baseline(), 2.0);
  EXPECT_LT(result.rig.baseline(), 5.0);
  // Written and read back in tt_camera's format, it is the same rig.
  const auto path = std::filesystem::temp_directory_path() / "tt_calib_roundtrip.yaml";
  camera::saveStereoRig(result.rig, path.string(), "test");
  const camera::StereoRig back = camera::loadStereoRig(path.string());
  EXPECT_NEAR(back.right.intrinsics().fx, result.rig.right.intrinsics().fx, 1e-9);
  EXPECT_NEAR(averageEpipolarError(back, left, right), result.epipolar_error_px, 1e-6);
  std::filesystem::remove(path);
}

TEST(StereoCalibration, RejectsTooFewPairs) {
  std::vector<std::vector<cv::Point2f>> one(1);
  EXPECT_THROW(calibrateStereo({}, one, one, {640, 480}), std::invalid_argument);
  std::vector<std::vector<cv::Point2f>> three(3), two(2);
  EXPECT_THROW(calibrateStereo({}, three, two, {640, 480}), std::invalid_argument);
}

TEST(StereoCalibration, FindChessboardFailsCleanlyOnBadImages) {
  std::vector<cv::Point2f> c;
  EXPECT_FALSE(findChessboard(cv::Mat(), {}, c));
  EXPECT_FALSE(findChessboard(cv::Mat(100, 100, CV_8UC1, cv::Scalar(128)), {}, c));
  EXPECT_FALSE(findChessboard(cv::Mat(100, 100, CV_32FC1, cv::Scalar(0.5)), {}, c));
}

}  // namespace
}  // namespace tt::calibration
