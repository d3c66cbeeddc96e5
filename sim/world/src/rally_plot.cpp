#include "tt/world/rally_plot.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tt::world {
namespace {

void writeBall(const std::string& path, const std::vector<tt::ball::BallState>& states) {
  std::ofstream out(path);
  out << "# t x y z\n";
  for (const auto& s : states) {
    out << fmt::format("{:.6f} {:.6f} {:.6f} {:.6f}\n", s.t, s.position.x(), s.position.y(),
                       s.position.z());
  }
}

}  // namespace

std::vector<tt::ball::BallState> sampleFlight(const tt::ball::BallModel& model,
                                              const tt::ball::BallState& from, double step_s,
                                              double duration_s, bool stop_at_table) {
  std::vector<tt::ball::BallState> out{from};
  tt::ball::BallState s = from;
  tt::ball::FlyOptions opt;
  opt.apply_bounce = !stop_at_table;
  for (double t = from.t + step_s; t <= from.t + duration_s + 1e-12; t += step_s) {
    opt.t_end = t;
    bool ended = false;
    for (;;) {
      const auto ev = tt::ball::flyToNextEvent(model, s, opt);
      if (ev == tt::ball::FlightEvent::kTimeLimit) {
        break;
      }
      if (ev != tt::ball::FlightEvent::kTableBounce || stop_at_table) {
        ended = true;
        break;
      }
      out.push_back(s);  // the bounce point itself, so the plot shows it sharply
    }
    out.push_back(s);
    if (ended) {
      break;
    }
  }
  return out;
}

std::vector<std::string> writeRallyPlots(const RallyPlotData& data, const std::string& dir,
                                         const std::string& stem) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string base = (fs::path(dir) / stem).string();
  writeBall(base + "_truth.dat", data.ball_truth);
  writeBall(base + "_return.dat", data.ball_return);
  {
    std::ofstream racket(base + "_racket.dat");
    racket << "# t x y z\n";
    for (const auto& r : data.racket) {
      const auto& p = r.pose.translation();
      racket << fmt::format("{:.6f} {:.6f} {:.6f} {:.6f}\n", r.t, p.x(), p.y(), p.z());
    }
    std::ofstream joints(base + "_joints.dat");
    joints << "# t q1..q7\n";
    for (const auto& j : data.joints) {
      joints << fmt::format("{:.6f}", j.t);
      for (int i = 0; i < tt::kinematics::kJointCount; ++i) {
        joints << fmt::format(" {:.6f}", j.q[i]);
      }
      joints << '\n';
    }
    std::ofstream reference(base + "_reference.dat");
    reference << "# t r1..r7\n";
    for (const auto& j : data.joint_reference) {
      reference << fmt::format("{:.6f}", j.t);
      for (int i = 0; i < tt::kinematics::kJointCount; ++i) {
        reference << fmt::format(" {:.6f}", j.q[i]);
      }
      reference << '\n';
    }
    std::ofstream observed(base + "_observed.dat");
    observed << "# t x y z\n";
    for (const auto& [t, p] : data.observed) {
      observed << fmt::format("{:.6f} {:.6f} {:.6f} {:.6f}\n", t, p.x(), p.y(), p.z());
    }
    std::ofstream predicted(base + "_predicted.dat");
    predicted << "# t_obs x y z t_stroke err_y_mm err_z_mm err_t_ms\n";
    for (const auto& p : data.predicted) {
      const auto& truth = data.true_stroke;
      predicted << fmt::format(
          "{:.6f} {:.6f} {:.6f} {:.6f} {:.6f} {} {} {}\n", p.t, p.stroke.x(), p.stroke.y(),
          p.stroke.z(), p.stroke_t,
          truth ? fmt::format("{:.3f}", 1e3 * (p.stroke.y() - truth->position.y())) : "NaN",
          truth ? fmt::format("{:.3f}", 1e3 * (p.stroke.z() - truth->position.z())) : "NaN",
          truth ? fmt::format("{:.3f}", 1e3 * (p.stroke_t - truth->t)) : "NaN");
    }
    std::ofstream marks(base + "_marks.dat");
    marks << "# x y z (contact, then target)\n";
    if (data.contact) {
      const auto& c = data.contact->ball_position;
      marks << fmt::format("{:.6f} {:.6f} {:.6f}\n", c.x(), c.y(), c.z());
    } else {
      marks << "NaN NaN NaN\n";
    }
    marks << fmt::format("\n\n{:.6f} {:.6f} 0\n", data.target.x(), data.target.y());
  }
  // gnuplot has trouble with empty data files: give it a NaN row.
  for (const char* suffix : {"_return.dat", "_racket.dat", "_joints.dat", "_truth.dat",
                             "_reference.dat", "_observed.dat", "_predicted.dat"}) {
    if (fs::file_size(base + suffix) < 16) {
      std::ofstream(base + suffix, std::ios::app) << "NaN NaN NaN NaN NaN NaN NaN NaN\n";
    }
  }

  const std::string title = fmt::format(
      "serve {}{}", data.serve,
      data.contact ? fmt::format(": contact at t = {:.3f} s, {:.1f} mm from the face centre",
                                 data.contact->t, 1e3 * data.contact->offset)
                   : std::string(": no contact"));
  std::ofstream gp(base + ".gp");
  gp << "set terminal pngcairo size 1200,600 font ',10'\n"
     << "set grid\nset key outside right top\n"
     << "set datafile missing 'NaN'\n"
     // The table top (z = 0, x in [-1.37, 1.37]) and the net at x = 0.
     << "set arrow 1 from -1.37,0 to 1.37,0 nohead lw 3 lc rgb '#1f4e9c'\n"
     << "set arrow 2 from 0,0 to 0,0.1525 nohead lw 2 lc rgb '#555555'\n"
     << fmt::format("set output '{}_side.png'\n", base)
     << fmt::format("set title \"{} (side view)\"\n", title)
     << "set xlabel 'x (m), toward the robot'\nset ylabel 'z (m)'\n"
     << "set xrange [-1.8:1.8]\nset yrange [-0.3:1.0]\nset size ratio -1\n"
     << fmt::format(
            "plot '{0}_truth.dat' u 2:4 w l lw 2 t 'ball truth', '{0}_return.dat' u 2:4 w l lw 2 t "
            "'returned ball', "
            "'{0}_racket.dat' u 2:4 w lp pt 1 ps 0.4 lw 1 t 'racket centre', '{0}_marks.dat' index "
            "0 u 1:3 w p "
            "pt 7 ps 1.5 t "
            "'contact', '{0}_observed.dat' u 2:4 w p pt 6 ps 0.6 t 'observed (vision)', "
            "'{0}_predicted.dat' u 2:4 w p pt 2 ps 0.8 t 'predicted stroke point'\n",
            base)
     << "unset arrow\n"
     // Top view: the table outline and the net line.
     << "set object 1 rect from -1.37,-0.7625 to 1.37,0.7625 fc rgb '#dde6f5' fs solid 0.5 behind\n"
     << "set arrow 3 from 0,-0.915 to 0,0.915 nohead lw 2 lc rgb '#555555'\n"
     << fmt::format("set output '{}_top.png'\n", base)
     << fmt::format("set title \"{} (top view)\"\n", title)
     << "set xlabel 'x (m)'\nset ylabel 'y (m), to the robot''s right'\n"
     << "set xrange [-1.8:1.8]\nset yrange [-1.0:1.0]\n"
     << fmt::format(
            "plot '{0}_truth.dat' u 2:3 w l lw 2 t 'ball truth', '{0}_return.dat' u 2:3 w l lw 2 t "
            "'returned ball', "
            "'{0}_racket.dat' u 2:3 w lp pt 1 ps 0.4 lw 1 t 'racket centre', '{0}_marks.dat' index "
            "0 u 1:2 w p "
            "pt 7 ps 1.5 t "
            "'contact', '{0}_marks.dat' index 1 u 1:2 w p pt 6 ps 2 t 'target', "
            "'{0}_observed.dat' u 2:3 w p pt 6 ps 0.6 t 'observed (vision)', "
            "'{0}_predicted.dat' u 2:3 w p pt 2 ps 0.8 t 'predicted stroke point'\n",
            base)
     << "unset object 1\nunset arrow\nset size noratio\nset autoscale\n"
     << fmt::format("set output '{}_joints.png'\n", base)
     << fmt::format("set title \"serve {} joint positions: measured (solid), sent (dashed)\"\n",
                    data.serve)
     << "set xlabel 't (s, world clock)'\nset ylabel 'q (rad)'\n"
     << fmt::format(
            "plot for [i=2:8] '{0}_joints.dat' u 1:i w l lw 1.5 lc i-1 t sprintf('q%d', i-1), "
            "for [i=2:8] '{0}_reference.dat' u 1:i w l dt 2 lw 1 lc i-1 notitle\n",
            base);
  const bool prediction_plot = !data.predicted.empty() && data.true_stroke.has_value();
  if (prediction_plot) {
    gp << fmt::format("set output '{}_prediction.png'\n", base)
       << fmt::format(
              "set title \"serve {} stroke-point prediction error against the true crossing "
              "(t = {:.3f} s)\"\n",
              data.serve, data.true_stroke->t)
       << "set xlabel 'observation time (s, world clock)'\n"
       << "set ylabel 'error (mm, ms)'\nset yrange [-60:60]\n"
       << fmt::format(
              "plot '{0}_predicted.dat' u 1:6 w lp pt 7 ps 0.5 t 'y (mm)', '' u 1:7 w lp pt 7 ps "
              "0.5 t 'z (mm)', '' u 1:8 w lp pt 7 ps 0.5 t 'time (ms)'\n",
              base);
  }
  gp.close();

  const std::string command = "gnuplot '" + base + ".gp' 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    throw std::runtime_error("cannot start gnuplot");
  }
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) {
    output += buffer;
  }
  if (::pclose(pipe) != 0) {
    throw std::runtime_error("gnuplot failed on " + base + ".gp: " + output);
  }
  std::vector<std::string> pngs = {base + "_side.png", base + "_top.png", base + "_joints.png"};
  if (prediction_plot) pngs.push_back(base + "_prediction.png");
  return pngs;
}

}  // namespace tt::world
