// tt_plot_stroke: plans one stroke from the ready posture and writes the racket
// trajectory (position, ZYZ Euler angles, velocity) and the joint trajectories
// as a PNG through gnuplot. Default: the paper's loop stroke (section 5).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tt/core/cli_checks.hpp"
#include "tt/geometry/euler_zyz.hpp"
#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/kinematics/stroke.hpp"

// Errors of the run are caught below; CLI11 throws before that only for a
// programming error (a duplicate option), which std::terminate reports.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  using namespace tt::kinematics;
  CLI::App app{"Plan a stroke and plot racket and joint trajectories (PNG)"};
  const CLI::Validator finite = tt::cli::finiteNumber();
  std::string config = std::string(TT_CONFIG_DIR) + "/robot.yaml";
  std::string out_dir = "plot_stroke_out";
  double stroke_time = 0.364;
  // The paper's loop stroke, given in the shoulder frame S (axes parallel to world).
  std::vector<double> position_s{-0.0265, 0.5239, -0.4420};
  std::vector<double> euler{0.0149, 2.1323, -3.0552};
  std::vector<double> velocity{0.2149, 0.4015, -0.1514};
  std::vector<double> omega{-3.2984, -0.5044, -3.5253};
  app.add_option("--config", config, "robot.yaml")->check(CLI::ExistingFile);
  app.add_option("--out-dir", out_dir, "folder for data, gnuplot script and PNG");
  app.add_option("--time", stroke_time, "stroke time T, s")
      ->check(CLI::Range(0.05, 2.0))
      ->check(finite);
  app.add_option("--position", position_s, "racket centre at T in the shoulder frame S, m")
      ->expected(3)
      ->check(finite);
  app.add_option("--euler", euler, "racket ZYZ Euler angles at T, rad")->expected(3)->check(finite);
  app.add_option("--velocity", velocity, "racket linear velocity at T, m/s")
      ->expected(3)
      ->check(finite);
  app.add_option("--omega", omega, "racket angular velocity at T, rad/s")
      ->expected(3)
      ->check(finite);
  CLI11_PARSE(app, argc, argv);

  try {
    const auto model = ArmModel::loadFile(config);
    StrokeRequest request;
    request.stroke_time = stroke_time;
    request.position =
        model.shoulderInWorld() * Vector3(position_s[0], position_s[1], position_s[2]);
    request.euler_zyz = {euler[0], euler[1], euler[2]};
    // S is parallel to world in config/robot.yaml; rotate anyway for other configs.
    const Matrix3 world_from_s = model.shoulderInWorld().linear();
    request.linear_velocity = world_from_s * Vector3(velocity[0], velocity[1], velocity[2]);
    request.angular_velocity = world_from_s * Vector3(omega[0], omega[1], omega[2]);
    StrokeWorkspace ws;
    JointTrajectory traj(4000);
    const Result result = planStroke(model, StrokeSettings{}, ws, request, traj);
    std::printf("plan: %s, %zu samples at %.0f ms (stroke sample %zu at t = %.4f s)\n",
                std::string(toString(result)).c_str(), traj.size(), traj.period() * 1e3,
                traj.strike_index, traj.time(traj.strike_index));
    if (result != Result::Ok && result != Result::TargetNotReachedInTime) {
      return 2;
    }
    const auto& d = ws.diagnostics;
    const Vector3 p_s = model.shoulderInWorld().inverse() * d.position;
    std::printf("at T: position (S) %.4f %.4f %.4f m (error %.3f mm)\n", p_s.x(), p_s.y(), p_s.z(),
                d.position_error * 1e3);
    std::printf("      ZYZ Euler %.4f %.4f %.4f rad (max error %.3f mrad)\n", d.euler_zyz.x(),
                d.euler_zyz.y(), d.euler_zyz.z(), d.euler_error * 1e3);
    std::printf("      velocity %.4f %.4f %.4f m/s (error %.3f mm/s)\n", d.linear_velocity.x(),
                d.linear_velocity.y(), d.linear_velocity.z(), d.velocity_error * 1e3);
    std::printf("      angular velocity %.4f %.4f %.4f rad/s (error %.3f mrad/s)\n",
                d.angular_velocity.x(), d.angular_velocity.y(), d.angular_velocity.z(),
                d.angular_velocity_error * 1e3);

    const std::filesystem::path dir(out_dir);
    std::filesystem::create_directories(dir);
    {
      std::ofstream out(dir / "stroke.dat");
      out << "# t  racket x y z (S, m)  alpha beta gamma (rad)  vx vy vz (m/s)  q1..q7 (rad)  "
             "qd1..qd7 (rad/s)\n";
      KinematicsData data;
      Jacobian jacobian;
      Vector3 e = request.euler_zyz;
      for (std::size_t i = 0; i < traj.size(); ++i) {
        forwardKinematics(model, traj.position(i), data);
        racketJacobianWorld(data, jacobian);
        const Vector3 p = model.shoulderInWorld().inverse() * data.racket.translation();
        tt::geometry::zyzFromRotationNear(data.racket.linear(), i == 0 ? request.euler_zyz : e, e);
        const Vector3 v = jacobian.topRows<3>() * traj.velocity(i);
        out << traj.time(i) << ' ' << p.transpose() << ' ' << e.transpose() << ' ' << v.transpose()
            << ' ' << traj.position(i).transpose() << ' ' << traj.velocity(i).transpose() << '\n';
      }
    }
    const double t_strike = traj.time(traj.strike_index);
    const double t_follow = traj.time(traj.follow_through_end);
    {
      std::ofstream gp(dir / "stroke.gp");
      const std::string data = (dir / "stroke.dat").string();
      gp << "set terminal pngcairo size 1400,1000 font ',10'\n"
         << "set output '" << (dir / "stroke.png").string() << "'\n"
         << "set multiplot layout 2,2 title 'Stroke from the ready posture: stroke point at t = "
         << t_strike << " s (solid line), follow-through until " << t_follow
         << " s (dashed), then return to ready'\n"
         << "set grid\nset xlabel 't [s]'\nset key outside right\n"
         << "set arrow 1 from " << t_strike << ", graph 0 to " << t_strike
         << ", graph 1 nohead lc rgb 'black'\n"
         << "set arrow 2 from " << t_follow << ", graph 0 to " << t_follow
         << ", graph 1 nohead dt 2 lc rgb 'black'\n"
         << "set title 'racket position (shoulder frame S)'\nset ylabel 'm'\n"
         << "plot '" << data
         << "' u 1:2 w l lw 2 t 'x', '' u 1:3 w l lw 2 t 'y', '' u 1:4 w l lw 2 t 'z'\n"
         << "set title 'racket ZYZ Euler angles'\nset ylabel 'rad'\n"
         << "plot '" << data
         << "' u 1:5 w l lw 2 t 'alpha', '' u 1:6 w l lw 2 t 'beta', '' u 1:7 w l lw 2 t 'gamma'\n"
         << "set title 'joint angles'\nset ylabel 'rad'\n"
         << "plot for [j=1:7] '" << data << "' u 1:(column(10+j)) w l lw 2 t sprintf('q%d', j)\n"
         << "set title 'joint velocities'\nset ylabel 'rad/s'\n"
         << "plot for [j=1:7] '" << data << "' u 1:(column(17+j)) w l lw 2 t sprintf('qd%d', j)\n"
         << "unset multiplot\n";
    }
    const std::string command = "gnuplot '" + (dir / "stroke.gp").string() + "'";
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr || pclose(pipe) != 0) {
      std::fprintf(stderr, "gnuplot failed; data and script are in %s\n", out_dir.c_str());
      return 1;
    }
    std::printf("wrote %s\n", (dir / "stroke.png").string().c_str());
    return result == Result::Ok ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tt_plot_stroke: %s\n", e.what());
    return 1;
  }
}
