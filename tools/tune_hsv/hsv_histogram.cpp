#include "hsv_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgproc.hpp>

namespace tt::tune_hsv {

void HsvHistogram::addDisc(const cv::Mat& bgr, double u, double v, double radius) {
  const int r = static_cast<int>(std::ceil(radius));
  const cv::Rect box =
      cv::Rect(static_cast<int>(u) - r, static_cast<int>(v) - r, 2 * r + 2, 2 * r + 2) &
      cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (box.area() <= 0) return;
  cv::Mat hsv;
  cv::cvtColor(bgr(box), hsv, cv::COLOR_BGR2HSV);
  for (int y = 0; y < hsv.rows; ++y) {
    for (int x = 0; x < hsv.cols; ++x) {
      const double dx = box.x + x - u, dy = box.y + y - v;
      if (dx * dx + dy * dy > radius * radius) continue;
      const cv::Vec3b p = hsv.at<cv::Vec3b>(y, x);
      hue[std::min<int>(p[0], 179)] += 1.0;
      sat[p[1]] += 1.0;
      val[p[2]] += 1.0;
      pixels += 1.0;
    }
  }
}

int percentile(const double* bins, int n, double fraction) {
  double total = 0.0;
  for (int i = 0; i < n; ++i) total += bins[i];
  double acc = 0.0;
  for (int i = 0; i < n; ++i) {
    acc += bins[i];
    if (acc >= fraction * total) return i;
  }
  return n - 1;
}

detection::SegmentationConfig suggest(const HsvHistogram& h,
                                      const detection::SegmentationConfig& current) {
  detection::SegmentationConfig s = current;
  // Hue of an orange ball sits well away from the 0/180 wrap; a red ball
  // would need a wrapped range, which this suggestion does not produce.
  s.hue_min = std::max(0, percentile(h.hue.data(), 180, 0.005) - 3);
  s.hue_max = std::min(179, percentile(h.hue.data(), 180, 0.995) + 3);
  s.sat_min = std::max(0, percentile(h.sat.data(), 256, 0.01) - 15);
  s.sat_max = 255;
  s.val_min = std::max(0, percentile(h.val.data(), 256, 0.01) - 15);
  s.val_max = 255;
  return s;
}

bool plotPng(const HsvHistogram& h, const detection::SegmentationConfig& s,
             const std::string& png_path, std::string& error) {
  const std::string data = png_path + ".dat";
  {
    std::ofstream f(data);
    for (int i = 0; i < 256; ++i) {
      f << i << ' ' << (i < 180 ? h.hue[static_cast<std::size_t>(i)] : 0.0) << ' '
        << h.sat[static_cast<std::size_t>(i)] << ' ' << h.val[static_cast<std::size_t>(i)] << '\n';
    }
    if (!f) {
      error = "cannot write " + data;
      return false;
    }
  }
  const std::string script = png_path + ".gp";
  {
    std::ofstream g(script);
    g << "set terminal pngcairo size 1200,400\n"
      << "set output '" << png_path << "'\n"
      << "set multiplot layout 1,3 title 'Ball pixels (" << static_cast<long>(h.pixels)
      << "): HSV histograms, suggested thresholds dashed'\n"
      << "set style fill solid 0.6\nunset key\n"
      << "set xlabel 'hue (OpenCV 0..179)'\nset xrange [0:180]\n"
      << "set arrow 1 from " << s.hue_min << ", graph 0 to " << s.hue_min
      << ", graph 1 nohead dt 2 lc rgb 'black'\n"
      << "set arrow 2 from " << s.hue_max << ", graph 0 to " << s.hue_max
      << ", graph 1 nohead dt 2 lc rgb 'black'\n"
      << "plot '" << data << "' using 1:2 with boxes lc rgb '#ff8800'\n"
      << "unset arrow 1\nunset arrow 2\n"
      << "set xlabel 'saturation'\nset xrange [0:256]\n"
      << "set arrow 3 from " << s.sat_min << ", graph 0 to " << s.sat_min
      << ", graph 1 nohead dt 2 lc rgb 'black'\n"
      << "plot '" << data << "' using 1:3 with boxes lc rgb '#cc4400'\n"
      << "unset arrow 3\n"
      << "set xlabel 'value'\n"
      << "set arrow 4 from " << s.val_min << ", graph 0 to " << s.val_min
      << ", graph 1 nohead dt 2 lc rgb 'black'\n"
      << "plot '" << data << "' using 1:4 with boxes lc rgb '#884400'\n"
      << "unset multiplot\n";
  }
  const std::string command = "gnuplot '" + script + "' 2>&1";
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) {
    error = "cannot run gnuplot";
    return false;
  }
  char buf[256];
  std::string output;
  while (std::fgets(buf, sizeof buf, p) != nullptr) output += buf;
  const int rc = pclose(p);
  if (rc != 0) {
    error = "gnuplot failed: " + output;
    return false;
  }
  return true;
}

}  // namespace tt::tune_hsv
