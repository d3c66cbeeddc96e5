// tt_calibrate_stereo: stereo calibration from chessboard image pairs,
// written in tt_camera's format (config/cameras.yaml). The world frame of the
// result is the left camera's; run tt_register_table next.
//
//   tt_calibrate_stereo --left l01.jpg l02.jpg ... --right r01.jpg r02.jpg ...
//       --cols 9 --rows 6 --square 0.025 --out config/cameras.yaml
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "tt/calibration/stereo_calibration.hpp"
#include "tt/camera/stereo_rig.hpp"
#include "tt/core/cli_checks.hpp"

// Errors of the run are caught below; CLI11 throws before that only for a
// programming error (a duplicate option), which std::terminate reports.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"Chessboard stereo calibration into config/cameras.yaml"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::vector<std::string> left_files, right_files;
  tt::calibration::ChessboardSpec spec;
  std::string out = "cameras.yaml";
  app.add_option("--left", left_files, "left images, in pair order")->required();
  app.add_option("--right", right_files, "right images, same order")->required();
  app.add_option("--cols", spec.inner_corners.width, "inner corners per row")
      ->check(CLI::Range(2, 100));
  app.add_option("--rows", spec.inner_corners.height, "inner corners per column")
      ->check(CLI::Range(2, 100));
  app.add_option("--square", spec.square_size_m, "square size (m)")
      ->check(CLI::Range(1e-4, 10.0))
      ->check(finite);
  app.add_option("--out", out, "output YAML (tt_camera's cameras.yaml format)");
  CLI11_PARSE(app, argc, argv);
  if (left_files.size() != right_files.size()) {
    std::fprintf(stderr, "error: %zu left but %zu right images\n", left_files.size(),
                 right_files.size());
    return 2;
  }
  try {
    std::vector<std::vector<cv::Point2f>> left, right;
    cv::Size size;
    for (std::size_t i = 0; i < left_files.size(); ++i) {
      const cv::Mat l = cv::imread(left_files[i], cv::IMREAD_GRAYSCALE);
      const cv::Mat r = cv::imread(right_files[i], cv::IMREAD_GRAYSCALE);
      std::printf("[%zu/%zu] %s + %s: ", i + 1, left_files.size(), left_files[i].c_str(),
                  right_files[i].c_str());
      if (l.empty() || r.empty()) {
        std::printf("cannot read, skipped\n");
        continue;
      }
      if (l.size() != r.size() || (!size.empty() && l.size() != size)) {
        std::printf("image size differs from the others, skipped\n");
        continue;
      }
      size = l.size();
      std::vector<cv::Point2f> cl, cr;
      const bool fl = tt::calibration::findChessboard(l, spec, cl);
      const bool fr = fl && tt::calibration::findChessboard(r, spec, cr);
      if (fl && fr) {
        left.push_back(std::move(cl));
        right.push_back(std::move(cr));
        std::printf("board found\n");
      } else {
        std::printf("board not found in the %s image, skipped\n", fl ? "right" : "left");
      }
      std::fflush(stdout);
    }
    const auto result = tt::calibration::calibrateStereo(
        spec, left, right, size, [](const std::string& s) { std::printf("%s...\n", s.c_str()); });
    std::printf(
        "pairs used %d\nstereo RMS reprojection error %.4f px (left alone %.4f, right alone "
        "%.4f)\naverage epipolar error %.4f px (OpenCV stereo_calib's metric)\nbaseline "
        "%.4f m\n",
        result.pairs, result.rms_px, result.left_rms_px, result.right_rms_px,
        result.epipolar_error_px, result.rig.baseline());
    const std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    char comment[512];
    std::snprintf(comment, sizeof comment,
                  "Written by tt_calibrate_stereo on %s from %d chessboard pairs (%dx%d inner "
                  "corners, %.4f m squares).\nStereo RMS %.4f px, average epipolar error %.4f px.\n"
                  "World frame = left camera frame: run tt_register_table for the table's frame.",
                  date, result.pairs, spec.inner_corners.width, spec.inner_corners.height,
                  spec.square_size_m, result.rms_px, result.epipolar_error_px);
    tt::camera::saveStereoRig(result.rig, out, comment);
    std::printf("wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
