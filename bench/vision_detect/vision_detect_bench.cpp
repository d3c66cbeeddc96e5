// Processing time per stereo pair and 3D accuracy of detector + stereo on the
// synthetic serves (4-10 m/s, default render settings), printed as a table.
// Three pipelines run on the same rendered pairs in the same run:
//   roi   : ours, tracking with a region of interest from the prediction
//   full  : ours, full-frame acquisition on every pair (no hint)
//   opencv: plain OpenCV per image (cvtColor to HSV, inRange, findContours,
//           fitEllipse on the largest contour) + the same triangulation
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "synthetic_sequence.hpp"
#include "tt/detection/detector_config.hpp"
#include "tt/stereo/stereo_config.hpp"
#include "tt/synthetic_stereo/render_settings.hpp"

namespace {

using namespace tt;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// The reference pipeline of the issue, with our thresholds.
class PlainOpenCvPipeline {
 public:
  explicit PlainOpenCvPipeline(const detection::SegmentationConfig& s)
      : lower_(s.hue_min, s.sat_min, s.val_min), upper_(s.hue_max, s.sat_max, s.val_max) {}

  bool detect(const cv::Mat& bgr, Eigen::Vector2d& centre) {
    cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
    cv::inRange(hsv_, lower_, upper_, mask_);
    cv::findContours(mask_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    std::size_t best = contours_.size();
    double best_area = 0.0;
    for (std::size_t i = 0; i < contours_.size(); ++i) {
      const double a = cv::contourArea(contours_[i]);
      if (contours_[i].size() >= 5 && a > best_area) {
        best_area = a;
        best = i;
      }
    }
    if (best == contours_.size()) return false;
    const cv::RotatedRect e = cv::fitEllipse(contours_[best]);
    centre = {e.center.x, e.center.y};
    return true;
  }

 private:
  cv::Scalar lower_, upper_;
  cv::Mat hsv_, mask_;
  std::vector<std::vector<cv::Point>> contours_;
};

}  // namespace

// Errors of the run are caught below; CLI11 throws before that only for a
// programming error (a duplicate option), which std::terminate reports.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"Detector + stereo: time per stereo pair and 3D accuracy on synthetic serves"};
  int serves = 20;
  std::uint64_t seed = 2026;
  std::string config_dir = TT_CONFIG_DIR;
  app.add_option("--serves", serves, "number of serves (4-10 m/s)")->check(CLI::Range(1, 500));
  // CLI11 reads "-1" into an unsigned seed as 2^64 - 1 and "" as 0.
  app.add_option("--seed", seed, "serve generator seed")->check(CLI::NonNegativeNumber);
  app.add_option("--config-dir", config_dir, "folder with cameras.yaml, vision.yaml, ...");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto rig = camera::loadStereoRig(config_dir + "/cameras.yaml");
    const auto settings =
        synthetic_stereo::loadRenderSettings(config_dir + "/synthetic_stereo.yaml");
    const auto detector_config = detection::loadDetectorConfig(config_dir + "/vision.yaml");
    const auto stereo_config = stereo::loadStereoConfig(config_dir + "/vision.yaml");
    std::printf("rendering the static scene...\n");
    synthetic_stereo::StereoRenderer renderer(rig, settings);
    const auto paths = vision_eval::makeServes(serves, 4.0, 10.0, seed);
    const double end = vision_eval::sequenceEnd(paths);
    std::printf("%d serves, %.2f s of video (%d pairs)\n", serves, end,
                static_cast<int>(end * settings.fps));

    vision_eval::StereoBallTracker tracker(rig, detector_config, stereo_config);
    vision_eval::StereoBallTracker acquire(rig, detector_config, stereo_config);
    PlainOpenCvPipeline plain(detector_config.segmentation);
    std::vector<double> full_s, opencv_s;
    int pairs = 0;
    const auto on_pair = [&](const cv::Mat& l, const cv::Mat& r) {
      auto t0 = Clock::now();
      (void)acquire.process(l, r, false);
      auto t1 = Clock::now();
      full_s.push_back(seconds(t0, t1));
      Eigen::Vector2d cl, cr;
      t0 = Clock::now();
      const bool ok = plain.detect(l, cl) & plain.detect(r, cr);
      if (ok) {
        stereo::StereoPoint p;
        (void)acquire.triangulator().triangulate(cl, Eigen::Matrix2d::Zero(), cr,
                                                 Eigen::Matrix2d::Zero(), p);
      }
      t1 = Clock::now();
      opencv_s.push_back(seconds(t0, t1));
      if (++pairs % 250 == 0) std::printf("  %d pairs processed\n", pairs);
    };
    const auto stats = vision_eval::runSequence(renderer, paths, end, tracker, on_pair);

    const double roi_med = percentile(stats.roi_pair_s, 0.5);
    const double full_med = percentile(full_s, 0.5);
    const double cv_med = percentile(opencv_s, 0.5);
    std::printf("\nTime per stereo pair (both images, detection + triangulation), ms\n");
    std::printf("%-34s %8s %8s %8s %8s %10s\n", "pipeline", "pairs", "median", "p90", "max",
                "opencv/x");
    const auto row = [&](const char* name, const std::vector<double>& v) {
      const double med = percentile(v, 0.5);
      std::printf("%-34s %8zu %8.3f %8.3f %8.3f %10.1f\n", name, v.size(), 1e3 * med,
                  1e3 * percentile(v, 0.9), 1e3 * percentile(v, 1.0), med > 0 ? cv_med / med : 0.0);
    };
    row("ours, ROI tracking", stats.roi_pair_s);
    row("ours, full-frame acquisition", full_s);
    row("ours, tracker pairs with a search", stats.full_pair_s);
    row("plain OpenCV full frame", opencv_s);
    std::printf(
        "goals: ROI median <= 0.5 ms, full-frame <= 2 ms; ROI %.3f ms, full %.3f ms; "
        "ratio OpenCV/ROI %.1f, OpenCV/full %.1f\n",
        1e3 * roi_med, 1e3 * full_med, cv_med / roi_med, cv_med / full_med);

    const double recall =
        static_cast<double>(stats.observed_required) / std::max(stats.required, 1);
    std::printf(
        "\nAccuracy (ROI tracking run): pairs %d, ball required in %d, observed %d "
        "(recall %.4f), false 3D observations %d\n",
        stats.frames, stats.required, stats.observed_required, recall, stats.false_observations);
    std::printf(
        "3D error vs ground truth: RMS %.3f mm, median %.3f mm, p99 %.3f mm, max %.3f mm "
        "(goal RMS <= 2 mm; paper < 5 mm)\n",
        1e3 * vision_eval::rms(stats.errors_m), 1e3 * percentile(stats.errors_m, 0.5),
        1e3 * percentile(stats.errors_m, 0.99), 1e3 * percentile(stats.errors_m, 1.0));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
