// tt_tune_hsv: runs the detector on sample frames, histograms the HSV values
// of the detected ball's pixels (inside 80 % of its radius), prints the
// percentiles and suggested thresholds as a config/vision.yaml snippet, and
// plots the histograms to a PNG. Headless.
//
//   tt_tune_hsv --out hsv.png frame1.png frame2.png ...
//   tt_tune_hsv --out hsv.png --synthetic 40   (frames of a ball rendered by
//                                             tt_synthetic_stereo)
//   tt_tune_hsv --ball 312,200,9 frame.png    (ball position given by hand,
//                                             when the thresholds miss it)
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "hsv_histogram.hpp"
#include "tt/camera/stereo_rig.hpp"
#include "tt/core/cli_checks.hpp"
#include "tt/detection/detector.hpp"
#include "tt/synthetic_stereo/render_settings.hpp"
#include "tt/synthetic_stereo/stereo_renderer.hpp"

// Errors of the run are caught below; CLI11 throws before that only for a
// programming error (a duplicate option), which std::terminate reports.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"HSV statistics of the ball pixels and suggested detector thresholds"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::vector<std::string> images;
  std::string config_dir = TT_CONFIG_DIR;
  std::string out = "hsv_histogram.png";
  std::vector<double> ball;
  int synthetic = 0;
  app.add_option("images", images, "sample frames (BGR images)");
  app.add_option("--config-dir", config_dir,
                 "folder with vision.yaml (and cameras.yaml, "
                 "synthetic_stereo.yaml for --synthetic)");
  app.add_option("--out", out, "PNG of the histograms");
  app.add_option("--ball", ball,
                 "u,v,radius of the ball (px) in every image, instead of "
                 "detecting it")
      ->delimiter(',')
      ->expected(3)
      ->check(finite)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--synthetic", synthetic, "render this many frames of a ball crossing the table")
      ->check(CLI::Range(0, 10000));
  CLI11_PARSE(app, argc, argv);
  if (images.empty() && synthetic == 0) {
    std::fprintf(stderr, "error: give sample images or --synthetic N\n");
    return 2;
  }
  try {
    const auto config = tt::detection::loadDetectorConfig(config_dir + "/vision.yaml");
    tt::detection::Detector detector(config);
    tt::tune_hsv::HsvHistogram hist;
    int used = 0, frames = 0;
    const auto take = [&](const cv::Mat& img, const std::string& name) {
      ++frames;
      double u = 0.0;
      double v = 0.0;
      double r = 0.0;
      if (ball.size() == 3) {
        u = ball[0];
        v = ball[1];
        r = ball[2];
      } else {
        tt::detection::Detection d;
        const auto st = detector.detect(img, nullptr, d);
        if (st != tt::detection::Status::kOk) {
          std::printf("%s: no ball (%s)\n", name.c_str(), tt::detection::toString(st));
          return;
        }
        u = d.u;
        v = d.v;
        r = d.radius_px;
      }
      hist.addDisc(img, u, v, 0.8 * r);
      ++used;
      std::printf("%s: ball at (%.1f, %.1f) r %.1f px\n", name.c_str(), u, v, r);
    };
    for (const auto& path : images) {
      const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
      if (img.empty()) {
        std::printf("%s: cannot read, skipped\n", path.c_str());
        continue;
      }
      take(img, path);
    }
    if (synthetic > 0) {
      namespace ss = tt::synthetic_stereo;
      const auto rig = tt::camera::loadStereoRig(config_dir + "/cameras.yaml");
      const auto settings = ss::loadRenderSettings(config_dir + "/synthetic_stereo.yaml");
      ss::StereoRenderer renderer(rig, settings);
      std::vector<ss::PathSample> samples;
      for (int i = 0; i <= 1000; ++i) {
        const double t = i * 1e-3;
        samples.push_back({t, Eigen::Vector3d(-1.2 + 2.4 * t, -0.3 + 0.5 * t, 0.35 - 0.2 * t)});
      }
      const ss::ScheduledPath path{0.0, ss::BallPath(samples)};
      cv::Mat img;
      ss::CameraTruth truth;
      for (int k = 0; k < synthetic; ++k) {
        const double t = 0.95 * k / synthetic;
        renderer.render(k % 2 == 0 ? tt::camera::Side::kLeft : tt::camera::Side::kRight, &path, t,
                        img, truth);
        take(img, "synthetic frame " + std::to_string(k));
      }
    }
    if (used == 0) {
      std::fprintf(stderr, "error: the ball was found in none of the %d frames; give --ball\n",
                   frames);
      return 1;
    }
    using tt::tune_hsv::percentile;
    std::printf("\n%d of %d frames, %.0f ball pixels\n", used, frames, hist.pixels);
    std::printf("%-10s %6s %6s %6s %6s %6s\n", "channel", "0.5%", "5%", "50%", "95%", "99.5%");
    const auto row = [](const char* name, const double* bins, int n) {
      std::printf("%-10s %6d %6d %6d %6d %6d\n", name, percentile(bins, n, 0.005),
                  percentile(bins, n, 0.05), percentile(bins, n, 0.5), percentile(bins, n, 0.95),
                  percentile(bins, n, 0.995));
    };
    row("hue", hist.hue.data(), 180);
    row("saturation", hist.sat.data(), 256);
    row("value", hist.val.data(), 256);
    const auto s = tt::tune_hsv::suggest(hist, config.segmentation);
    std::printf(
        "\nsuggested (config/vision.yaml, detector.segmentation):\n"
        "    hue_min: %d\n    hue_max: %d\n    sat_min: %d\n    sat_max: %d\n"
        "    val_min: %d\n    val_max: %d\n",
        s.hue_min, s.hue_max, s.sat_min, s.sat_max, s.val_min, s.val_max);
    std::string error;
    if (!tt::tune_hsv::plotPng(hist, s, out, error)) {
      std::fprintf(stderr, "error: %s\n", error.c_str());
      return 1;
    }
    std::printf("wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
