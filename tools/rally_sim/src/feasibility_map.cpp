#include "tt/rally/feasibility_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <map>
#include <stdexcept>

#include "tt/estimation/stroke_prediction.hpp"
#include "tt/kinematics/arm_angle_ik.hpp"
#include "tt/kinematics/collision.hpp"
#include "tt/kinematics/joint_stroke.hpp"
#include "tt/pipeline/stroke_builder.hpp"
#include "tt/pipeline/stroke_collision.hpp"
#include "tt/pipeline/stroke_search.hpp"
#include "tt/strike/return_planner.hpp"
#include "tt/world/ball_states.hpp"

namespace tt::rally {
namespace {

using kinematics::Matrix3;
using kinematics::Vector3;

// A rotation whose z axis is n.
Matrix3 faceAlong(const Vector3& n) {
  const Vector3 z = n.normalized();
  const Vector3 helper = std::abs(z.z()) < 0.9 ? Vector3::UnitZ() : Vector3::UnitY();
  const Vector3 x = helper.cross(z).normalized();
  Matrix3 r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

// Calls visit(q, branch) for the joint vectors inside the limits that put
// the face centre at p facing the opponent: face normals on cones of the
// given tilts around -x (6 around each non-zero tilt), 12 rolls about the
// normal, every IK branch and `psi_samples` arm angles per feasible
// interval. Stops when visit returns true; returns whether one did.
template <typename Visit>
bool forEachFacingPosture(const kinematics::ArmModel& arm, const Vector3& p,
                          std::initializer_list<double> tilts, int psi_samples,
                          kinematics::ArmAngleSolution& ik, Visit&& visit) {
  constexpr int kRolls = 12;
  for (const double tilt : tilts) {
    const int around = tilt == 0.0 ? 1 : 6;
    for (int a = 0; a < around; ++a) {
      const double phi = 2.0 * M_PI * a / around;
      const Vector3 n(-std::cos(tilt), std::sin(tilt) * std::cos(phi),
                      std::sin(tilt) * std::sin(phi));
      const Matrix3 face = faceAlong(n);
      for (int r = 0; r < kRolls; ++r) {
        kinematics::Transform pose = kinematics::Transform::Identity();
        pose.linear() =
            face * Eigen::AngleAxisd(2.0 * M_PI * r / kRolls, Vector3::UnitZ()).toRotationMatrix();
        pose.translation() = p;
        if (kinematics::solveArmAngleIk(arm, pose, ik) != kinematics::Result::Ok) continue;
        for (int b = 0; b < kinematics::kArmAngleBranches; ++b) {
          const auto& branch = ik.branches[static_cast<std::size_t>(b)];
          for (int k = 0; k < branch.interval_count; ++k) {
            const auto& iv = branch.intervals[static_cast<std::size_t>(k)];
            for (int s = 0; s < psi_samples; ++s) {
              kinematics::JointVector q;
              kinematics::armAngleJoints(
                  arm, ik, b, iv.lower + (iv.upper - iv.lower) * (s + 0.5) / psi_samples, q);
              if (arm.withinLimits(q, 1e-9) && visit(q, b)) return true;
            }
          }
        }
      }
    }
  }
  return false;
}

// Some pose facing the opponent (normal within 70 deg of -x, either rubber)
// puts the face centre at p inside the limits and clear of the obstacles.
bool reachableFacing(const kinematics::ArmModel& arm, const Vector3& p,
                     kinematics::ArmAngleSolution& ik, kinematics::KinematicsData& fk) {
  return forEachFacingPosture(arm, p, {0.0, 0.61, 1.22}, 6, ik,
                              [&](const kinematics::JointVector& q, int /*branch*/) {
                                kinematics::forwardKinematics(arm, q, fk);
                                return !kinematics::checkCollision(arm, fk, 0.0).collides;
                              });
}

// Row-major index of cell (r, c) (rows and columns are small and non-negative).
std::size_t cellIndex(const FeasibilityMap& map, int r, int c) noexcept {
  return static_cast<std::size_t>(r) * static_cast<std::size_t>(map.cols) +
         static_cast<std::size_t>(c);
}

// Why an option was not playable, in words.
std::string failureText(const pipeline::StrokeEvaluation& e) {
  switch (e.failure) {
    case pipeline::OptionFailure::limits:
    case pipeline::OptionFailure::collision:
      if (e.posture.limit == kinematics::PostureLimit::collision &&
          e.posture.collision_phase >= 0) {
        // Which posture of the stroke met what: the fix differs for each.
        static constexpr const char* kPhase[] = {"contact", "backswing", "follow-through"};
        return fmt::format("{} posture collides ({}-{})",
                           kPhase[std::clamp(e.posture.collision_phase, 0, 2)],
                           kinematics::armPartName(e.posture.collision.part),
                           kinematics::obstacleName(e.posture.collision.obstacle));
      }
      return std::string(kinematics::toString(e.posture.limit));
    case pipeline::OptionFailure::ik:
      return "no IK inside the joint limits";
    case pipeline::OptionFailure::reach:
      return "racket beyond the reach";
    case pipeline::OptionFailure::return_plan:
      return fmt::format("no return plan ({})", strike::toString(e.strike.status));
    case pipeline::OptionFailure::none:
      break;
  }
  return "none";
}

// The pipeline's stages for one option from rest, as the pipeline plays its
// first plan: return plan and posture (StrokeSearch), the joint stroke
// (stroke_builder + planJointStroke) and its collision check.
class StrokeTrial {
 public:
  struct Outcome {
    bool feasible = false;
    int rank = 0;     ///< how far the option got (for the most telling failure)
    std::string why;  ///< "feasible" or the failure
  };

  explicit StrokeTrial(const RallySim& sim)
      : sim_(sim),
        planner_(sim.models().ball.model, sim.models().ball.racket, sim.models().strokes),
        policy_(sim.models().strategy ? &*sim.models().strategy : nullptr),
        search_(sim.pipelineConfig(), sim.arm(), planner_, policy_),
        traj_(static_cast<std::size_t>(sim.pipelineConfig().trajectory_capacity)) {}

  /// The strategy's default target of `pattern` (the fixed target without one).
  [[nodiscard]] Eigen::Vector2d target(strike::StrokePattern pattern) const {
    return policy_ != nullptr ? policy_->defaultTarget(pattern) : sim_.pipelineConfig().target;
  }

  /// The option from rest at `rest`, starting `lead` before the contact.
  Outcome run(const pipeline::StrikeCandidate& c, strike::StrokePattern pattern,
              const kinematics::JointVector& rest, double lead) {
    const pipeline::PipelineConfig& pc = sim_.pipelineConfig();
    const kinematics::ArmModel& arm = sim_.arm();
    if (!search_.evaluateOption(c, pattern, target(pattern), rest, c.ball.t - lead, lead)) {
      const pipeline::StrokeEvaluation& l = search_.last();
      return {false,
              l.failure == pipeline::OptionFailure::limits ? 40 : 10 + static_cast<int>(l.failure),
              failureText(l)};
    }
    const kinematics::StrokeRequest sr = pipeline::buildStrokeRequest(
        pc, arm, search_.last(), lead, rest, kinematics::JointVector::Zero(), false);
    const kinematics::Result res =
        kinematics::planJointStroke(arm, sim_.models().joint_stroke, ws_, sr, traj_);
    if (res != kinematics::Result::Ok) {
      return {false, 50, "joint stroke beyond the limits"};
    }
    if (const auto col = pipeline::checkStrokeCollision(arm, traj_, pc.collision_margin_m, fk_);
        col.collides) {
      return {false, 60,
              fmt::format("path collision {}-{}", kinematics::armPartName(col.report.part),
                          kinematics::obstacleName(col.report.obstacle))};
    }
    return {true, 100, "feasible"};
  }

 private:
  const RallySim& sim_;
  strike::ReturnPlanner planner_;
  const strike::StrategyPolicy* policy_;
  pipeline::StrokeSearch search_;
  kinematics::JointStrokeWorkspace ws_;
  kinematics::JointTrajectory traj_;
  kinematics::KinematicsData fk_;
};

}  // namespace

ball::Vec3 meanIncomingVelocity(const RallySim& sim, int count) {
  const world::IncomingPlan plan = world::planIncoming(sim.world(), count);
  ball::Vec3 v = ball::Vec3::Zero();
  for (const world::PlannedServe& s : plan.serves) v += s.at_stroke_plane.velocity;
  return v / static_cast<double>(std::max<std::size_t>(1, plan.serves.size()));
}

FeasibilityMap computeFeasibilityMap(const RallySim& sim, const FeasibilityMapSettings& settings,
                                     const std::function<void(int, int)>& progress) {
  const pipeline::PipelineConfig& pc = sim.pipelineConfig();
  const kinematics::ArmModel& arm = sim.arm();
  StrokeTrial trial(sim);
  kinematics::ArmAngleSolution ik;
  kinematics::KinematicsData fk;
  const kinematics::JointVector rest = pc.ready_count > 0 ? pc.ready_postures[0] : arm.ready();

  FeasibilityMap map;
  map.pattern = settings.pattern;
  map.plane_x = sim.world().serve.stroke_plane_x;
  map.cols =
      static_cast<int>(std::floor((settings.y_max - settings.y_min) / settings.step + 1e-9)) + 1;
  map.rows =
      static_cast<int>(std::floor((settings.z_max - settings.z_min) / settings.step + 1e-9)) + 1;
  map.cells.resize(static_cast<std::size_t>(map.rows) * static_cast<std::size_t>(map.cols));
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      FeasibilityCell& cell = map.cells[cellIndex(map, r, c)];
      cell.y = settings.y_min + settings.step * c;
      cell.z = settings.z_max - settings.step * r;
      const Vector3 p(map.plane_x, cell.y, cell.z);
      cell.reachable = reachableFacing(arm, p, ik, fk);
      if (!cell.reachable) continue;
      ++map.reachable;
      pipeline::StrikeCandidate candidate;
      candidate.plane_x = map.plane_x;
      candidate.ball.position = p;
      candidate.ball.velocity = settings.incoming_velocity;
      candidate.ball.t = pc.approach_time_s;
      for (const strike::StrokePattern pattern : strike::kAllPatterns) {
        if (settings.pattern && *settings.pattern != pattern) continue;
        const StrokeTrial::Outcome o = trial.run(candidate, pattern, rest, pc.approach_time_s);
        if (!o.feasible) {
          ++map.failures[o.why];
          continue;
        }
        cell.feasible |= 1U << static_cast<unsigned>(pattern);
        ++map.per_pattern[static_cast<std::size_t>(pattern)];
      }
      if (cell.feasible != 0) ++map.feasible;
    }
    if (progress) progress(r + 1, map.rows);
  }
  return map;
}

std::string formatFeasibilityMap(const FeasibilityMap& map) {
  std::string out = fmt::format(
      "stroke region on the plane x = {:.2f} m, {}; '#' feasible, '.' reachable facing the "
      "opponent but no stroke, ' ' not reachable\n",
      map.plane_x,
      map.pattern ? fmt::format("pattern {}", strike::toString(*map.pattern))
                  : std::string("any of the five patterns"));
  if (!map.cells.empty()) {
    out += fmt::format("  rows: z (m) above the table; columns: y = {:.2f} .. {:.2f} m\n",
                       map.cells.front().y, map.cells[static_cast<std::size_t>(map.cols - 1)].y);
  }
  for (int r = 0; r < map.rows; ++r) {
    out += fmt::format("  {:.2f}  ", map.cells[cellIndex(map, r, 0)].z);
    for (int c = 0; c < map.cols; ++c) {
      const FeasibilityCell& cell = map.cells[cellIndex(map, r, c)];
      out += cell.feasible != 0 ? '#' : (cell.reachable ? '.' : ' ');
    }
    out += '\n';
  }
  const auto share = [&](int n) { return map.reachable > 0 ? 100.0 * n / map.reachable : 0.0; };
  for (const strike::StrokePattern p : strike::kAllPatterns) {
    if (map.pattern && *map.pattern != p) continue;
    out += fmt::format("  {:<10} {:3d} of {} reachable cells ({:.1f} %)\n", strike::toString(p),
                       map.per_pattern[static_cast<std::size_t>(p)], map.reachable,
                       share(map.per_pattern[static_cast<std::size_t>(p)]));
  }
  if (!map.failures.empty()) {
    out += "  why a pattern was not feasible in a reachable cell (cells x patterns):\n";
    for (const auto& [why, n] : map.failures) out += fmt::format("    {:5d}  {}\n", n, why);
  }
  out += fmt::format("coverage: {} of {} reachable cells ({:.1f} %)\n", map.feasible, map.reachable,
                     share(map.feasible));
  return out;
}

void writeFeasibilityPng(const FeasibilityMap& map, const std::string& png_path) {
  const std::string dat = png_path + ".dat";
  const std::string gp = png_path + ".gp";
  {
    std::ofstream d(dat);
    if (!d) throw std::runtime_error("feasibility map: cannot write " + dat);
    // Value per cell: -1 not reachable, 0 reachable only, else the number of feasible patterns.
    for (int r = map.rows - 1; r >= 0; --r) {
      for (int c = 0; c < map.cols; ++c) {
        const FeasibilityCell& cell = map.cells[cellIndex(map, r, c)];
        const int value = !cell.reachable ? -1 : __builtin_popcount(cell.feasible);
        d << cell.y << ' ' << cell.z << ' ' << value << '\n';
      }
      d << '\n';
    }
    if (!d) throw std::runtime_error("feasibility map: cannot write " + dat);
  }
  {
    std::ofstream g(gp);
    if (!g) throw std::runtime_error("feasibility map: cannot write " + gp);
    const double share = map.reachable > 0 ? 100.0 * map.feasible / map.reachable : 0.0;
    g << "set terminal pngcairo size 1000,420 font 'sans,11'\n"
      << "set output '" << png_path << "'\n"
      << "set title 'Stroke feasibility on the plane x = " << fmt::format("{:.2f}", map.plane_x)
      << " m (" << (map.pattern ? std::string(strike::toString(*map.pattern)) : "any pattern")
      << "): coverage " << map.feasible << " of " << map.reachable << " reachable cells ("
      << fmt::format("{:.1f}", share) << " %)'\n"
      << "set xlabel 'y (m) across the table, toward the robot right'\n"
      << "set ylabel 'z (m) above the table'\n"
      << "set size ratio -1\nset view map\n"
      << "set cbrange [-1:" << (map.pattern ? 1 : 5) << "]\n"
      << "set palette defined (-1 'white', 0 '#d9d9d9', 0.01 '#fde725', " << (map.pattern ? 1 : 5)
      << " '#21908d')\n"
      << "set cblabel 'feasible patterns (-1: not reachable, 0: reachable only)'\n"
      << "plot '" << dat << "' using 1:2:3 with image notitle\n";
  }
  const std::string cmd = "gnuplot '" + gp + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    throw std::runtime_error("feasibility map: gnuplot failed on " + gp);
  }
}

namespace {

// The path of each ball through the hitting window, seen perfectly, and the
// hitting candidates left after `reaction_s` from its launch.
pipeline::StrikeCandidates oracleCandidates(const RallySim& sim, const world::PlannedServe& ball,
                                            double reaction_s) {
  const pipeline::PipelineConfig& pc = sim.pipelineConfig();
  const estimation::PredictedPath path =
      estimation::predictPath(sim.world().ball.model, ball.launch, estimation::Mat9::Zero(),
                              pipeline::pathRequest(pc, sim.world().serve.stroke_plane_x, 3.0, 0));
  pipeline::StrikeCandidates cands;
  pipeline::collectCandidates(pc, sim.arm(), path, ball.launch.t + reaction_s, pc.min_stroke_time_s,
                              cands);
  return cands;
}

struct OracleBall {
  int rank = -1;
  std::string why;
  std::string detail;  ///< where and how, when feasible
};

// The best option of one ball from rest at any of `rests` (stops at the first feasible one).
OracleBall bestOption(StrokeTrial& trial, const RallySim& sim, const world::PlannedServe& ball,
                      const pipeline::StrikeCandidates& cands,
                      const std::vector<kinematics::JointVector>& rests, double reaction_s) {
  const pipeline::PipelineConfig& pc = sim.pipelineConfig();
  OracleBall best;
  if (cands.count == 0) {
    best.why = fmt::format("no candidate (low {} reach {} soon {} before {})", cands.too_low,
                           cands.out_of_reach, cands.too_soon, cands.before_bounce);
    return best;
  }
  const double ready_t = ball.launch.t + reaction_s;
  for (int k = 0; k < cands.count && best.rank < 100; ++k) {
    const pipeline::StrikeCandidate& c = cands.items[static_cast<std::size_t>(k)];
    for (std::size_t r = 0; r < rests.size() && best.rank < 100; ++r) {
      for (const strike::StrokePattern pattern : strike::kAllPatterns) {
        const double lead = std::min(pc.approach_time_s, c.ball.t - ready_t);
        const StrokeTrial::Outcome o = trial.run(c, pattern, rests[r], lead);
        if (o.rank > best.rank) {
          best.rank = o.rank;
          best.why = o.why;
          best.detail = o.feasible ? fmt::format(" (x {:.2f} m, {}, ready posture {}, {:.3f} s)",
                                                 c.plane_x, strike::toString(pattern), r + 1, lead)
                                   : std::string();
        }
        if (o.feasible) break;
      }
    }
  }
  return best;
}

// The pipeline's ready postures (robot.yaml's ready without any).
std::vector<kinematics::JointVector> readyPostures(const RallySim& sim) {
  const pipeline::PipelineConfig& pc = sim.pipelineConfig();
  std::vector<kinematics::JointVector> rests;
  rests.reserve(static_cast<std::size_t>(pc.ready_count) + 1);
  for (int r = 0; r < pc.ready_count; ++r) {
    rests.push_back(pc.ready_postures[static_cast<std::size_t>(r)]);
  }
  if (rests.empty()) rests.push_back(sim.arm().ready());
  return rests;
}

}  // namespace

std::string oracleReport(const RallySim& sim, const std::vector<world::PlannedServe>& balls,
                         double reaction_s) {
  StrokeTrial trial(sim);
  const std::vector<kinematics::JointVector> rests = readyPostures(sim);
  std::map<std::string, int> tally;
  std::string out;
  for (const world::PlannedServe& ball : balls) {
    const pipeline::StrikeCandidates cands = oracleCandidates(sim, ball, reaction_s);
    const OracleBall best = bestOption(trial, sim, ball, cands, rests, reaction_s);
    ++tally[best.why];
    out += fmt::format("ball {:3d}: stroke point ({:.2f}, {:.2f}, {:.2f}) candidates {}: {}{}\n",
                       ball.index, ball.at_stroke_plane.position.x(),
                       ball.at_stroke_plane.position.y(), ball.at_stroke_plane.position.z(),
                       cands.count, best.why, best.detail);
  }
  out += "best outcome per ball:\n";
  for (const auto& [what, n] : tally) out += fmt::format("  {:4d}  {}\n", n, what);
  return out;
}

std::vector<ReadyCandidate> searchReadyPostures(const RallySim& sim,
                                                const std::vector<world::PlannedServe>& balls,
                                                const ReadySearchSettings& settings,
                                                const std::function<void(int, int)>& progress) {
  const kinematics::ArmModel& arm = sim.arm();
  const kinematics::JointLimits& lim = arm.limits();
  const double margin = sim.pipelineConfig().collision_margin_m;
  // Candidate postures: per racket position and IK branch, the collision-free
  // one (face toward the opponent within 35 degrees, any roll and arm angle)
  // farthest from the joint limits.
  std::vector<ReadyCandidate> candidates;
  kinematics::ArmAngleSolution ik;
  kinematics::KinematicsData fk;
  for (const Vector3& p : settings.racket_positions) {
    std::array<ReadyCandidate, kinematics::kArmAngleBranches> per_branch{};
    for (auto& c : per_branch) c.limit_distance = -1.0;
    (void)forEachFacingPosture(
        arm, p, {0.0, 0.61}, 8, ik, [&](const kinematics::JointVector& q, int b) {
          double closest = 1.0;
          for (int i = 0; i < kinematics::kJointCount; ++i) {
            closest = std::min(closest, std::min(q(i) - lim.lower(i), lim.upper(i) - q(i)) /
                                            (lim.upper(i) - lim.lower(i)));
          }
          ReadyCandidate& best = per_branch[static_cast<std::size_t>(b)];
          if (closest <= best.limit_distance) return false;
          kinematics::forwardKinematics(arm, q, fk);
          if (kinematics::checkCollision(arm, fk, margin).collides) return false;
          best.racket = p;
          best.joints = q;
          best.limit_distance = closest;
          return false;  // every posture is a candidate
        });
    for (const auto& c : per_branch) {
      if (c.limit_distance >= 0.0) candidates.push_back(c);
    }
  }
  // Each candidate as the only ready posture, over the same perfectly seen balls.
  StrokeTrial trial(sim);
  std::vector<pipeline::StrikeCandidates> cands;
  cands.reserve(balls.size());
  for (const auto& ball : balls) cands.push_back(oracleCandidates(sim, ball, settings.reaction_s));
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::vector<kinematics::JointVector> rest{candidates[k].joints};
    for (std::size_t i = 0; i < balls.size(); ++i) {
      if (bestOption(trial, sim, balls[i], cands[i], rest, settings.reaction_s).rank >= 100) {
        ++candidates[k].feasible;
      }
    }
    if (progress) progress(static_cast<int>(k) + 1, static_cast<int>(candidates.size()));
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const ReadyCandidate& a, const ReadyCandidate& b) {
                     return a.feasible > b.feasible ||
                            (a.feasible == b.feasible && a.limit_distance > b.limit_distance);
                   });
  return candidates;
}

std::string formatReadySearch(const std::vector<ReadyCandidate>& ranked, int balls, int shown) {
  std::string out = fmt::format(
      "ready posture candidates: {} (racket position, feasible balls of {} with a perfect "
      "prediction from rest there, closest joint-limit distance as a share of the range)\n",
      ranked.size(), balls);
  out += "  rank  racket x     y     z   feasible  limit  joints (rad)\n";
  for (int k = 0; k < std::min<int>(shown, static_cast<int>(ranked.size())); ++k) {
    const ReadyCandidate& c = ranked[static_cast<std::size_t>(k)];
    std::string joints;
    for (int i = 0; i < kinematics::kJointCount; ++i) {
      joints += fmt::format("{}{:.4f}", i == 0 ? "[" : ", ", c.joints(i));
    }
    out +=
        fmt::format("  {:4d}  {:8.2f} {:5.2f} {:5.2f}  {:8d}  {:5.2f}  {}]\n", k + 1, c.racket.x(),
                    c.racket.y(), c.racket.z(), c.feasible, c.limit_distance, joints);
  }
  return out;
}

}  // namespace tt::rally
