// tt_workspace: joint-space sampling of the arm, PNG of the workspace sections
// (gnuplot) and a report of the stroke plane the racket reaches facing the opponent.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "tt/core/cli_checks.hpp"
#include "tt/core/config.hpp"
#include "tt/kinematics/arm_model.hpp"
#include "tt/workspace/workspace.hpp"

namespace {

int runGnuplot(const std::filesystem::path& script) {
  const std::string command = "gnuplot '" + script.string() + "'";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    return -1;
  }
  return pclose(pipe);
}

int run(int argc, char** argv) {
  CLI::App app{"Arm workspace: joint-space sampling, sections (PNG) and stroke-plane coverage"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::string config = std::string(TT_CONFIG_DIR) + "/robot.yaml";
  std::string out_dir = "workspace_out";
  tt::workspace::SampleOptions options;
  app.add_option("--config", config, "robot.yaml")->check(CLI::ExistingFile);
  app.add_option("--out-dir", out_dir, "folder for data, gnuplot script and PNGs");
  app.add_option("--samples", options.samples, "joint-space samples")
      ->check(CLI::Range(1000, 100000000));
  // CLI11 reads "-1" into an unsigned seed as 2^64 - 1 and "" as 0.
  app.add_option("--seed", options.seed, "random seed")->check(CLI::NonNegativeNumber);
  app.add_option("--plane-x", options.stroke_plane_x, "stroke plane x, m")->check(finite);
  CLI11_PARSE(app, argc, argv);

  try {
    const auto model = tt::kinematics::ArmModel::loadFile(config);
    std::filesystem::create_directories(out_dir);
    std::printf("sampling %llu configurations within the joint limits...\n",
                static_cast<unsigned long long>(options.samples));
    const auto result =
        tt::workspace::sampleWorkspace(model, options, [](std::uint64_t done, std::uint64_t total) {
          std::printf("  %3.0f%% (%llu / %llu)\n", 100.0 * static_cast<double>(done) / total,
                      static_cast<unsigned long long>(done),
                      static_cast<unsigned long long>(total));
          std::fflush(stdout);
        });

    const std::filesystem::path dir(out_dir);
    {
      std::ofstream points(dir / "racket_points.dat");
      points << "# x y z facing (world, m)\n";
      const std::size_t stride = std::max<std::size_t>(1, result.samples.size() / 60000);
      for (std::size_t i = 0; i < result.samples.size(); i += stride) {
        const auto& s = result.samples[i];
        points << s.x << ' ' << s.y << ' ' << s.z << ' ' << (s.facing ? 1 : 0) << '\n';
      }
      std::ofstream plane(dir / "stroke_plane.dat");
      plane << "# y z reached facing (cell centres, m; counts)\n";
      const auto& map = result.plane;
      for (int iz = 0; iz < map.nz; ++iz) {
        for (int iy = 0; iy < map.ny; ++iy) {
          const auto c = map.cell(iy, iz);
          plane << options.y_min + (iy + 0.5) * options.cell << ' '
                << options.z_min + (iz + 0.5) * options.cell << ' ' << map.reached[c] << ' '
                << map.facing[c] << '\n';
        }
        plane << '\n';
      }
    }
    const auto shoulder = model.shoulderInWorld().translation();
    {
      std::ofstream gp(dir / "workspace.gp");
      gp << "set terminal pngcairo size 1500,560 font ',10'\n"
         << "set output '" << (dir / "workspace_sections.png").string() << "'\n"
         << "set multiplot layout 1,3 title 'Racket workspace (world frame, "
         << result.samples.size() << " joint-space samples; red: face toward the opponent)'\n"
         << "set size ratio -1\nset grid\n"
         // table outline and stroke plane on every section
         << "set style line 1 lc rgb '#1f77b4' pt 7 ps 0.15\n"
         << "set style line 2 lc rgb '#d62728' pt 7 ps 0.15\n"
         << "set title 'top view (x-y)'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
         << "set object 1 rect from -1.37,-0.7625 to 1.37,0.7625 fs empty border lc rgb 'black'\n"
         << "set arrow 1 from " << options.stroke_plane_x << ",-1.2 to " << options.stroke_plane_x
         << ",1.6 nohead dt 2 lc rgb 'black'\n"
         << "plot [0.4:2.3][-0.8:1.6] '" << (dir / "racket_points.dat").string()
         << "' u 1:($4==0?$2:1/0) ls 1 t 'reached', '' u 1:($4==1?$2:1/0) ls 2 t 'facing', '+' u ("
         << shoulder.x() << "):(" << shoulder.y() << ") w p pt 2 ps 2 lc rgb 'black' t 'shoulder'\n"
         << "unset object 1\nunset arrow 1\n"
         << "set title 'side view (x-z)'\nset xlabel 'x [m]'\nset ylabel 'z [m]'\n"
         << "set object 2 rect from -1.37,-0.76 to 1.37,0 fs empty border lc rgb 'black'\n"
         << "set arrow 2 from " << options.stroke_plane_x << ",-0.8 to " << options.stroke_plane_x
         << ",1.5 nohead dt 2 lc rgb 'black'\n"
         << "plot [0.4:2.3][-0.8:1.5] '" << (dir / "racket_points.dat").string()
         << "' u 1:($4==0?$3:1/0) ls 1 t 'reached', '' u 1:($4==1?$3:1/0) ls 2 t 'facing'\n"
         << "unset object 2\nunset arrow 2\n"
         << "set title 'stroke plane x = " << options.stroke_plane_x
         << " m: cells reached facing the opponent'\nset xlabel 'y [m]'\nset ylabel 'z above table "
            "[m]'\n"
         << "set view map\nset palette defined (0 'white', 1 '#fdd0a2', 10 '#d62728')\nset cbrange "
            "[0:10]\n"
         << "plot [" << options.y_min << ":" << options.y_max << "][" << options.z_min << ":"
         << options.z_max << "] '" << (dir / "stroke_plane.dat").string()
         << "' u 1:2:($4>10?10:$4) w image t ''\n"
         << "unset multiplot\n";
    }
    const int status = runGnuplot(dir / "workspace.gp");
    if (status != 0) {
      std::fprintf(stderr, "gnuplot failed (status %d); data and script are in %s\n", status,
                   out_dir.c_str());
    } else {
      std::printf("wrote %s\n", (dir / "workspace_sections.png").string().c_str());
    }

    // Report: the reached region of the stroke plane above the table.
    const auto& map = result.plane;
    double y_lo = 1e9, y_hi = -1e9, z_lo = 1e9, z_hi = -1e9;
    for (int iz = 0; iz < map.nz; ++iz) {
      for (int iy = 0; iy < map.ny; ++iy) {
        if (map.facing[map.cell(iy, iz)] == 0) {
          continue;
        }
        const double y = options.y_min + (iy + 0.5) * options.cell;
        const double z = options.z_min + (iz + 0.5) * options.cell;
        y_lo = std::min(y_lo, y);
        y_hi = std::max(y_hi, y);
        z_lo = std::min(z_lo, z);
        z_hi = std::max(z_hi, z);
      }
    }
    std::printf("stroke plane x = %.3f m, z in [%.2f, %.2f] m above the table, %.0f mm cells:\n",
                options.stroke_plane_x, options.z_min, options.z_max, options.cell * 1e3);
    for (int iz = map.nz - 1; iz >= 0; --iz) {
      std::printf("  z %4.2f |", options.z_min + (iz + 0.5) * options.cell);
      for (int iy = 0; iy < map.ny; ++iy) {
        const auto c = map.cell(iy, iz);
        std::putchar(map.facing[c] > 0 ? '#' : (map.reached[c] > 0 ? '+' : '.'));
      }
      std::printf("|\n");
    }
    std::printf(
        "         y from %.2f to %.2f m; '#': reached facing the opponent, '+': reached only\n",
        options.y_min, options.y_max);
    if (y_lo <= y_hi) {
      std::printf(
          "facing the opponent: y in [%.2f, %.2f] m, z in [%.2f, %.2f] m above the table; "
          "%.1f%% of the mapped cells\n",
          y_lo - 0.5 * options.cell, y_hi + 0.5 * options.cell, z_lo - 0.5 * options.cell,
          z_hi + 0.5 * options.cell, 100.0 * map.coveredFraction());
    } else {
      std::printf(
          "the racket never reaches the stroke plane above the table facing the opponent\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tt_workspace: %s\n", e.what());
    return 1;
  }
}

}  // namespace

// Run-time errors are handled inside run(); what reaches here is CLI11's
// construction error (a programming error) or std::bad_alloc.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tt_workspace: %s\n", e.what());
    return 1;
  }
}
