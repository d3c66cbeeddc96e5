// tt_register_table: re-expresses a calibrated rig (e.g. from
// tt_calibrate_stereo, world = left camera) in the table's world frame from
// points of known world position clicked in both images: the table's corners,
// the net posts' tops or markers.
//
//   tt_register_table --rig cameras.yaml --points table_points.yaml --out config/cameras.yaml
//
// table_points.yaml:
//   points:
//     - {world: [-1.37, -0.7625, 0.0], left: [u, v], right: [u, v]}
//     - ...              (at least 3, not collinear; the 4 corners are best)
#include <CLI/CLI.hpp>
#include <cstdio>

#include "tt/calibration/table_registration.hpp"
#include "tt/camera/stereo_rig.hpp"
#include "tt/core/config.hpp"

// Errors of the run are caught below; CLI11 throws before that only for a
// programming error (a duplicate option), which std::terminate reports.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  CLI::App app{"World frame of the stereo rig from table points seen by both cameras"};
  std::string rig_path, points_path, out;
  app.add_option("--rig", rig_path, "calibrated rig (cameras.yaml format)")->required();
  app.add_option("--points", points_path, "YAML list of points: world, left, right")->required();
  app.add_option("--out", out, "output rig YAML")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const tt::camera::StereoRig rig = tt::camera::loadStereoRig(rig_path);
    const auto root = tt::config::Reader::loadFile(points_path);
    std::vector<tt::calibration::RegistrationPoint> points;
    for (const auto& p : root.list("points")) {
      const auto w = p.getVector<double>("world", 3);
      const auto l = p.getVector<double>("left", 2);
      const auto r = p.getVector<double>("right", 2);
      points.push_back({{w[0], w[1], w[2]}, {l[0], l[1]}, {r[0], r[1]}});
    }
    root.finish();
    std::printf("registering %zu points\n", points.size());
    const auto reg = tt::calibration::registerTable(rig, points);
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::printf("  point %zu (%.4f, %.4f, %.4f): residual %.2f mm\n", i, points[i].world.x(),
                  points[i].world.y(), points[i].world.z(), 1e3 * reg.residuals_m[i]);
    }
    std::printf("RMS residual %.2f mm, scale rig->world %.5f\n", 1e3 * reg.rms_m, reg.scale);
    if (std::abs(reg.scale - 1.0) > 0.02) {
      std::printf(
          "warning: scale differs from 1 by more than 2 %%: check the chessboard square "
          "size and the world coordinates\n");
    }
    const auto c = reg.rig.left.centreInWorld();
    const auto d = reg.rig.right.centreInWorld();
    std::printf("left camera at (%.3f, %.3f, %.3f) m, right at (%.3f, %.3f, %.3f) m\n", c.x(),
                c.y(), c.z(), d.x(), d.y(), d.z());
    char comment[256];
    std::snprintf(comment, sizeof comment,
                  "Registered to the table frame by tt_register_table from %zu points, RMS "
                  "residual %.2f mm.",
                  points.size(), 1e3 * reg.rms_m);
    tt::camera::saveStereoRig(reg.rig, out, comment);
    std::printf("wrote %s\n", out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
