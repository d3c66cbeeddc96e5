#include "tt/detection/detector_config.hpp"

namespace tt::detection {
namespace {

std::array<double, 3> readTriple(const tt::config::Reader& r, std::string_view key,
                                 std::array<double, 3> fallback, double lo, double hi) {
  if (!r.has(key)) return fallback;
  const auto v = r.getVector<double>(key, 3);
  for (double x : v) {
    if (!(x >= lo && x <= hi)) r.fail(key, "every element must be within the allowed range");
  }
  return {v[0], v[1], v[2]};
}

}  // namespace

DetectorConfig readDetectorConfig(const tt::config::Reader& d) {
  DetectorConfig c;
  c.acquire_stride = d.getOr<int>("acquire_stride", c.acquire_stride, 1, 8);
  c.fallback_full_frame = d.getOr<bool>("fallback_full_frame", c.fallback_full_frame);
  c.max_width = d.getOr<int>("max_width", c.max_width, 16, 8192);
  c.max_height = d.getOr<int>("max_height", c.max_height, 16, 8192);

  if (auto s = d.optionalChild("segmentation")) {
    auto& g = c.segmentation;
    g.gain_bgr = readTriple(*s, "gain_bgr", g.gain_bgr, 0.1, 10.0);
    g.use_hue = s->getOr<bool>("use_hue", g.use_hue);
    g.hue_min = s->getOr<int>("hue_min", g.hue_min, 0, 179);
    g.hue_max = s->getOr<int>("hue_max", g.hue_max, 0, 179);
    g.sat_min = s->getOr<int>("sat_min", g.sat_min, 0, 255);
    g.sat_max = s->getOr<int>("sat_max", g.sat_max, 0, 255);
    g.val_min = s->getOr<int>("val_min", g.val_min, 0, 255);
    g.val_max = s->getOr<int>("val_max", g.val_max, 0, 255);
    g.signal_weights_bgr = readTriple(*s, "signal_weights_bgr", g.signal_weights_bgr, -4.0, 4.0);
    g.signal_min = s->getOr<double>("signal_min", g.signal_min, -1020.0, 1020.0);
    if (g.sat_min > g.sat_max) s->fail("sat_min", "must not exceed sat_max");
    if (g.val_min > g.val_max) s->fail("val_min", "must not exceed val_max");
  }
  if (auto s = d.optionalChild("shape")) {
    auto& g = c.shape;
    g.min_radius_px = s->getOr<double>("min_radius_px", g.min_radius_px, 1.0, 500.0);
    g.max_radius_px = s->getOr<double>("max_radius_px", g.max_radius_px, 1.0, 500.0);
    g.radius_tolerance = s->getOr<double>("radius_tolerance", g.radius_tolerance, 0.05, 0.95);
    g.min_axis_ratio = s->getOr<double>("min_axis_ratio", g.min_axis_ratio, 0.05, 1.0);
    g.min_fill = s->getOr<double>("min_fill", g.min_fill, 0.1, 1.0);
    g.max_candidates = s->getOr<int>("max_candidates", g.max_candidates, 1, 64);
    if (g.min_radius_px >= g.max_radius_px) s->fail("min_radius_px", "must be below max_radius_px");
  }
  if (auto s = d.optionalChild("edge")) {
    auto& g = c.edge;
    g.rays = s->getOr<int>("rays", g.rays, 8, 1024);
    g.step_px = s->getOr<double>("step_px", g.step_px, 0.05, 1.0);
    g.rim_offset_px = s->getOr<double>("rim_offset_px", g.rim_offset_px, 0.0, 10.0);
    g.min_contrast = s->getOr<double>("min_contrast", g.min_contrast, 1.0, 1020.0);
    g.min_points = s->getOr<int>("min_points", g.min_points, 6, 1024);
    if (g.min_points > g.rays) s->fail("min_points", "must not exceed rays");
  }
  if (auto s = d.optionalChild("fit")) {
    auto& g = c.fit;
    g.max_iterations = s->getOr<int>("max_iterations", g.max_iterations, 1, 200);
    g.tukey_c = s->getOr<double>("tukey_c", g.tukey_c, 1.0, 20.0);
    g.max_rms_px = s->getOr<double>("max_rms_px", g.max_rms_px, 0.01, 10.0);
    g.min_inlier_fraction =
        s->getOr<double>("min_inlier_fraction", g.min_inlier_fraction, 0.1, 1.0);
    g.min_core_fill = s->getOr<double>("min_core_fill", g.min_core_fill, 0.0, 1.0);
  }
  return c;
}

DetectorConfig loadDetectorConfig(const std::string& path) {
  const auto root = tt::config::Reader::loadFile(path);
  const auto detector = root.child("detector");
  DetectorConfig c = readDetectorConfig(detector);
  detector.finish();
  return c;
}

}  // namespace tt::detection
