#include "tt/rally_export/rally_messages.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "tt/kinematics/forward_kinematics.hpp"
#include "tt/world/rally_plot.hpp"
#include "tt/world/truth_file.hpp"

namespace tt::rally_export {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tt::world::BallLogKind;
using tt::world::Vec3;

std::string requireFile(const std::string& dir, const char* name) {
  const auto path = (fs::path(dir) / name).string();
  if (!fs::is_regular_file(path)) {
    throw RallyExportError(fmt::format(
        "{} is missing (a rally folder of scripts/main_job.sh holds serves.csv, feedback.csv, "
        "ball_log.csv, world_epoch_ns.txt and motion_stats.json)",
        path));
  }
  return path;
}

// int64 as a JSON string: protobuf's JSON mapping, and exact beyond 2^53.
json nanos(std::int64_t ns) {
  return std::to_string(ns);
}

json timestamp(std::int64_t ns) {
  return {{"sec", ns / 1'000'000'000}, {"nsec", ns % 1'000'000'000}};
}

json pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return {{"position", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
          {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

json colour(double r, double g, double b, double a = 1.0) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

// A scene entity with every member Foxglove's schema requires.
json entity(std::int64_t t_ns, const std::string& id, std::int64_t lifetime_ns) {
  return {{"timestamp", timestamp(t_ns)},
          {"frame_id", "world"},
          {"id", id},
          {"lifetime", timestamp(lifetime_ns)},
          {"frame_locked", false},
          {"metadata", json::array()},
          {"arrows", json::array()},
          {"cubes", json::array()},
          {"spheres", json::array()},
          {"cylinders", json::array()},
          {"lines", json::array()},
          {"triangles", json::array()},
          {"texts", json::array()},
          {"models", json::array()}};
}

json cube(const Vec3& centre, const Vec3& size, const json& rgba) {
  return {{"pose", pose(centre, Eigen::Quaterniond::Identity())},
          {"size", {{"x", size.x()}, {"y", size.y()}, {"z", size.z()}}},
          {"color", rgba}};
}

json sceneUpdate(json entities) {
  return {{"deletions", json::array()}, {"entities", std::move(entities)}};
}

class Builder {
 public:
  std::size_t channel(const std::string& topic, const std::string& schema, const char* encoding) {
    out_.channels.push_back({topic, schema, encoding});
    return out_.channels.size() - 1;
  }
  void add(std::size_t channel, std::int64_t t_ns, const json& message) {
    out_.messages.push_back({channel, t_ns, message.dump()});
  }
  RallyMessages finish() {
    std::stable_sort(
        out_.messages.begin(), out_.messages.end(),
        [](const Message& a, const Message& b) { return a.log_time_ns < b.log_time_ns; });
    return std::move(out_);
  }

 private:
  RallyMessages out_;
};

}  // namespace

RallyLogs readRallyLogs(const std::string& dir) {
  if (!fs::is_directory(dir)) throw RallyExportError(fmt::format("'{}' is not a folder", dir));
  RallyLogs logs;
  logs.dir = dir;
  const auto serves = requireFile(dir, "serves.csv");
  const auto feedback = requireFile(dir, "feedback.csv");
  const auto ball_log = requireFile(dir, "ball_log.csv");
  const auto epoch = requireFile(dir, "world_epoch_ns.txt");
  const auto stats_path = requireFile(dir, "motion_stats.json");
  logs.serves = tt::world::readServes(serves);
  const auto stats = tt::world::readMotionStats(stats_path);
  logs.clock_offset_ns = stats.producer_clock_offset_ns;
  logs.producer = stats.producer.value_or("");
  logs.epoch_motion_ns = tt::world::readWorldEpoch(epoch) - logs.clock_offset_ns;
  logs.feedback = tt::world::readFeedbackLog(feedback, logs.epoch_motion_ns);
  if (logs.feedback.torn_lines > 0) {
    throw RallyExportError(fmt::format(
        "{}: the last line is cut off (no newline: motion_node stopped mid-write, or the file "
        "was truncated)",
        feedback));
  }
  tt::world::BallLogInfo info;
  logs.physics =
      tt::world::readTruthPhysics((fs::path(dir) / tt::world::kTruthPhysicsFileName).string());
  logs.ball_log = tt::world::readBallLog(ball_log, logs.epoch_motion_ns, &info);
  if (info.torn_lines > 0) {
    throw RallyExportError(fmt::format(
        "{}: the last line is cut off (no newline: motion_node stopped mid-write, or the file "
        "was truncated)",
        ball_log));
  }
  return logs;
}

RallyMessages rallyMessages(const RallyLogs& logs, const tt::world::WorldConfig& config,
                            const tt::kinematics::ArmModel& arm, const ExportSettings& settings) {
  Builder b;
  const auto observations = b.channel("/tt/observations", "tt.v1.TrackEntry", "protobuf");
  const auto predictions = b.channel("/tt/predictions", "tt.v1.StrokePrediction", "protobuf");
  const auto plans = b.channel("/tt/plans", "tt.v1.PlannedStroke", "protobuf");
  const auto states = b.channel("/tt/pipeline_state", "tt.v1.PipelineState", "protobuf");
  const auto joints = b.channel("/tt/joint_states", "tt.v1.JointState", "protobuf");
  const auto tf = b.channel("/tf", "foxglove.FrameTransforms", "json");
  const auto scene = b.channel("/scene", "foxglove.SceneUpdate", "json");

  // World seconds back onto the motion clock (exact to the nanosecond: the
  // logs' offsets from the epoch are far below 2^53 ns).
  const auto motionNs = [&logs](double t) {
    return logs.epoch_motion_ns + static_cast<std::int64_t>(std::llround(t * 1e9));
  };

  // The robot's ball log.
  std::uint64_t sequence = 0;
  for (const auto& r : logs.ball_log) {
    const auto t = motionNs(r.t);
    switch (r.kind) {
      case BallLogKind::kObservation:
        if (r.position) {
          const json obs = {{"sequence", std::to_string(++sequence)},
                            {"capture_time_ns", nanos(t + logs.clock_offset_ns)},
                            {"x_m", r.position->x()},
                            {"y_m", r.position->y()},
                            {"z_m", r.position->z()}};
          b.add(observations, t, {{"observation", obs}, {"capture_time_motion_ns", nanos(t)}});
        }
        if (!r.prediction.empty()) {
          json p = {{"observation_time_ns", nanos(t)}, {"status", r.prediction}};
          if (r.stroke_t && r.stroke) {
            p["stroke_time_ns"] = nanos(motionNs(*r.stroke_t));
            p["x_m"] = r.stroke->x();
            p["y_m"] = r.stroke->y();
            p["z_m"] = r.stroke->z();
          }
          b.add(predictions, t, p);
        }
        break;
      case BallLogKind::kPlan: {
        json plan = json::object();
        if (r.stroke_t) plan["hit_time_ns"] = nanos(motionNs(*r.stroke_t));
        if (r.position) {
          plan["x_m"] = r.position->x();
          plan["y_m"] = r.position->y();
          plan["z_m"] = r.position->z();
        }
        json stroke = {{"plan", plan}, {"pattern", r.pattern}};
        if (r.target) {
          stroke["target_x_m"] = r.target->x();
          stroke["target_y_m"] = r.target->y();
        }
        b.add(plans, t, stroke);
        break;
      }
      case BallLogKind::kState:
        b.add(states, t, {{"time_ns", nanos(t)}, {"state", r.state}, {"skip", r.skip}});
        break;
    }
  }

  // Joint states at the servo's rate; the arm's frames and the racket at the scene's.
  const auto& names = arm.jointNames();
  const auto& measured = logs.feedback.measured;
  const auto& reference = logs.feedback.reference;
  tt::kinematics::KinematicsData fk;
  const auto period_ns = static_cast<std::int64_t>(std::llround(settings.scene_period_s * 1e9));
  std::int64_t next_scene = std::numeric_limits<std::int64_t>::min();
  for (std::size_t i = 0; i < measured.size(); ++i) {
    const auto t = motionNs(measured[i].t);
    json state = {
        {"time_ns", nanos(t)},
        {"name", json(std::vector<std::string>(names.begin(), names.end()))},
        {"position_rad",
         std::vector<double>(measured[i].q.data(), measured[i].q.data() + measured[i].q.size())}};
    if (i < reference.size()) {
      state["reference_rad"] =
          std::vector<double>(reference[i].q.data(), reference[i].q.data() + reference[i].q.size());
    }
    b.add(joints, t, state);
    if (t < next_scene) continue;
    next_scene = t + period_ns;
    tt::kinematics::forwardKinematics(arm, measured[i].q, fk);
    json transforms = json::array();
    const auto frame = [&](const std::string& child, const tt::kinematics::Transform& T) {
      const Eigen::Quaterniond q(T.rotation());
      const Eigen::Vector3d p = T.translation();
      transforms.push_back(
          {{"timestamp", timestamp(t)},
           {"parent_frame_id", "world"},
           {"child_frame_id", child},
           {"translation", {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}}},
           {"rotation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}});
    };
    for (std::size_t k = 0; k < fk.frames.size(); ++k)
      frame(fmt::format("arm_frame_{}", k), fk.frames[k]);
    frame("racket", fk.racket);
    b.add(tf, t, {{"transforms", std::move(transforms)}});
    // The racket face as a thin cylinder along its normal z_R.
    json racket = entity(t, "racket", 0);
    racket["cylinders"].push_back(
        {{"pose", pose(fk.racket.translation(), Eigen::Quaterniond(fk.racket.rotation()))},
         {"size",
          {{"x", 2 * config.racket_radius_m}, {"y", 2 * config.racket_radius_m}, {"z", 0.01}}},
         {"bottom_scale", 1.0},
         {"top_scale", 1.0},
         {"color", colour(0.82, 0.13, 0.19)}});
    b.add(scene, t, sceneUpdate(json::array({std::move(racket)})));
  }

  // The table and the net, once (lifetime 0: until replaced).
  const auto& table = config.ball.model.table;
  const std::int64_t t_first = measured.empty()
                                   ? logs.epoch_motion_ns
                                   : std::min(logs.epoch_motion_ns, motionNs(measured.front().t));
  json fixed = entity(t_first, "table", 0);
  fixed["cubes"].push_back(
      cube(Vec3(0, 0, -0.015), Vec3(table.length, table.width, 0.03), colour(0.12, 0.42, 0.27)));
  fixed["cubes"].push_back(cube(Vec3(0, 0, table.net_height / 2),
                                Vec3(0.005, table.width + 2 * table.net_overhang, table.net_height),
                                colour(0.95, 0.95, 0.95, 0.6)));
  b.add(scene, t_first, sceneUpdate(json::array({std::move(fixed)})));

  // The true ball of every serve (the physics it flew with): the incoming
  // flight until the end of its truth, as the cameras saw it (the contact is
  // world_sim score's to find).
  const auto& world_physics = logs.physics ? *logs.physics : config.physics;
  for (const auto& serve : logs.serves) {
    const auto physics = tt::world::ballPhysics(world_physics, serve.seed);
    for (const auto& s :
         tt::world::sampleFlight(physics.model, serve.launch, settings.scene_period_s,
                                 config.truth_duration_s, false)) {
      const auto t = motionNs(s.t);
      json ball = entity(t, "ball", period_ns * 2);
      ball["spheres"].push_back({{"pose", pose(s.position, Eigen::Quaterniond::Identity())},
                                 {"size",
                                  {{"x", 2 * table.ball_radius},
                                   {"y", 2 * table.ball_radius},
                                   {"z", 2 * table.ball_radius}}},
                                 {"color", colour(1.0, 0.48, 0.0)}});
      b.add(scene, t, sceneUpdate(json::array({std::move(ball)})));
    }
  }
  return b.finish();
}

}  // namespace tt::rally_export
