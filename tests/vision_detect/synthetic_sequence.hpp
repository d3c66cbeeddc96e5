// Synthetic benchmark sequences for the detector + stereo (tests and
// bench/vision_detect): serves at 4-10 m/s from tt_ball's generator rendered
// by tt_synthetic_stereo through the default rig, and a small tracker that
// gives each camera an ROI hint from a constant-velocity prediction of the
// last two 3D points (full-frame search to acquire and re-acquire).
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "tt/ball/config.hpp"
#include "tt/ball/serve.hpp"
#include "tt/ball/trajectory.hpp"
#include "tt/camera/stereo_rig.hpp"
#include "tt/detection/detector.hpp"
#include "tt/stereo/triangulator.hpp"
#include "tt/synthetic_stereo/stereo_renderer.hpp"

namespace tt::vision_eval {

namespace ss = tt::synthetic_stereo;

/// `count` valid serves with launch speed in [min_speed, max_speed], each
/// from launch until it passes the stroke plane (or 0.9 s), back to back
/// with `gap_s` of empty scene between them.
inline std::vector<ss::ScheduledPath> makeServes(int count, double min_speed, double max_speed,
                                                 std::uint64_t seed, double gap_s = 0.1) {
  tt::ball::BallConfig c = tt::ball::loadBallConfig(std::string(TT_CONFIG_DIR) + "/ball.yaml");
  c.serve.speed = {min_speed, max_speed};
  std::vector<ss::ScheduledPath> paths;
  double start = gap_s;
  for (int i = 0; i < count; ++i) {
    const tt::ball::BallState s0 = tt::ball::generateServe(c.model, c.serve, seed + i);
    const auto traj = tt::ball::sampleTrajectory(c.model, s0, 1000.0, 0.9);
    std::vector<ss::PathSample> samples;
    for (const auto& t : traj.samples) {
      samples.push_back({t.state.t - s0.t, t.state.position});
      if (t.state.position.x() > 1.45) break;  // past the stroke plane
    }
    const double duration = samples.back().t;
    paths.push_back(ss::ScheduledPath{start, ss::BallPath(std::move(samples))});
    start += duration + gap_s;
  }
  return paths;
}

inline double sequenceEnd(const std::vector<ss::ScheduledPath>& paths) {
  double end = 0.0;
  for (const auto& p : paths) end = std::max(end, p.start_s + p.path.endTime());
  return end + 0.05;
}

inline const ss::ScheduledPath* pathAt(const std::vector<ss::ScheduledPath>& paths, double t) {
  for (const auto& p : paths) {
    if (t >= p.start_s && t <= p.start_s + p.path.endTime() - p.path.startTime()) return &p;
  }
  return nullptr;
}

/// Both detectors, the triangulator and the ROI prediction. process() is
/// allocation-free.
class StereoBallTracker {
 public:
  StereoBallTracker(const camera::StereoRig& rig, const detection::DetectorConfig& detector,
                    const stereo::StereoConfig& stereo)
      : triangulator_(rig, stereo),
        detectors_{detection::Detector(detector), detection::Detector(detector)} {}

  struct Result {
    bool observed = false;
    stereo::StereoPoint point;
    detection::Status status[2] = {detection::Status::kNotFound, detection::Status::kNotFound};
    stereo::StereoStatus stereo_status = stereo::StereoStatus::kDegenerate;
    bool used_roi = false;
    bool full_frame[2] = {false, false};  // a camera fell back to / used a full-frame search
  };

  /// One stereo pair. `use_roi` false forces full-frame acquisition.
  Result process(const cv::Mat& left, const cv::Mat& right, bool use_roi = true) noexcept {
    Result r;
    const cv::Mat* images[2] = {&left, &right};
    detection::RoiHint hints[2];
    const bool predict = use_roi && history_ >= 2;
    Eigen::Vector3d predicted = last_;
    if (predict) predicted = last_ + (last_ - previous_);
    detection::Detection d[2];
    for (int i = 0; i < 2; ++i) {
      const detection::RoiHint* hint = nullptr;
      const auto side = static_cast<camera::Side>(i);
      Eigen::Vector2d px;
      if (use_roi && history_ >= 1 && triangulator_.rig().camera(side).project(predicted, px)) {
        const double radius = triangulator_.expectedRadiusPx(side, predicted);
        hints[i] = {px.x(), px.y(), predict ? 3.0 * radius + 12.0 : 6.0 * radius + 40.0, radius};
        hint = &hints[i];
        r.used_roi = true;
      }
      r.status[i] = detectors_[i].detect(*images[i], hint, d[i]);
      r.full_frame[i] = hint == nullptr || d[i].full_frame;
    }
    if (r.status[0] == detection::Status::kOk && r.status[1] == detection::Status::kOk) {
      const stereo::BallMeasurement ml{{d[0].u, d[0].v}, d[0].covariance, d[0].radius_px};
      const stereo::BallMeasurement mr{{d[1].u, d[1].v}, d[1].covariance, d[1].radius_px};
      r.stereo_status = triangulator_.triangulateBall(ml, mr, r.point);
      r.observed = r.stereo_status == stereo::StereoStatus::kOk;
    }
    if (r.observed) {
      previous_ = last_;
      last_ = r.point.position;
      history_ = std::min(history_ + 1, 2);
    } else {
      history_ = 0;
    }
    return r;
  }

  void reset() noexcept { history_ = 0; }
  [[nodiscard]] const stereo::Triangulator& triangulator() const noexcept { return triangulator_; }

 private:
  stereo::Triangulator triangulator_;
  detection::Detector detectors_[2];
  Eigen::Vector3d last_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d previous_{Eigen::Vector3d::Zero()};
  int history_ = 0;
};

/// A frame where the ball must be observed: fully in both images (centre at
/// least radius + 2 px inside) and at least 75 % unoccluded in both.
inline bool ballRequired(const ss::CameraTruth truth[2], const camera::StereoRig& rig,
                         const stereo::Triangulator& t, const Eigen::Vector3d& position) {
  for (int i = 0; i < 2; ++i) {
    const auto side = static_cast<camera::Side>(i);
    const double r = t.expectedRadiusPx(side, position);
    if (!truth[i].in_view || truth[i].visible_fraction < 0.75 ||
        !rig.camera(side).isInside(truth[i].centre, r + 2.0)) {
      return false;
    }
  }
  return true;
}

struct SequenceStats {
  int frames = 0;
  int required = 0;              // frames where the ball must be observed
  int observed_required = 0;     // of those, observed within 2 cm of the truth
  int observations = 0;          // all 3D observations
  int false_observations = 0;    // > 5 cm from the truth or with no ball in play
  std::vector<double> errors_m;  // 3D error of each correct observation (required frames)
  std::vector<Eigen::Vector3d> error_vectors;  // estimate - truth, same frames as errors_m
  std::vector<Eigen::Vector3d> truths;         // truth, same frames
  std::vector<std::string> false_reports;      // what each false observation was
  std::vector<double> roi_pair_s;   // time per pair found by ROI tracking in both cameras
  std::vector<double> full_pair_s;  // time per pair with a full-frame search in a camera
};

/// Renders and processes [0, end) of `paths` at the renderer's frame rate.
/// `on_pair` (may be empty) is called per pair with the images (benchmarks).
template <typename OnPair>
SequenceStats runSequence(ss::StereoRenderer& renderer, const std::vector<ss::ScheduledPath>& paths,
                          double end_s, StereoBallTracker& tracker, OnPair&& on_pair) {
  SequenceStats s;
  const double fps = renderer.settings().fps;
  const double exposure = renderer.settings().exposure_s;
  cv::Mat images[2];
  const auto& rig = tracker.triangulator().rig();
  for (int k = 0; static_cast<double>(k) / fps < end_s; ++k) {
    const double t0 = static_cast<double>(k) / fps;
    const double mid = t0 + 0.5 * exposure;
    const ss::ScheduledPath* path = pathAt(paths, mid);
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    // Only a path with a truth at mid-exposure is rendered, so a frame at a
    // path's very end cannot show a ball the truth does not know.
    if (path != nullptr &&
        !path->path.positionAt(mid - path->start_s + path->path.startTime(), position)) {
      path = nullptr;
    }
    const bool in_play = path != nullptr;
    ss::CameraTruth truth[2];
    for (int i = 0; i < 2; ++i) {
      renderer.render(static_cast<camera::Side>(i), path, t0, images[i], truth[i]);
    }
    const auto tic = std::chrono::steady_clock::now();
    const auto result = tracker.process(images[0], images[1]);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - tic).count();
    if (result.full_frame[0] || result.full_frame[1]) {
      s.full_pair_s.push_back(seconds);
    } else {
      s.roi_pair_s.push_back(seconds);
    }
    on_pair(images[0], images[1]);
    ++s.frames;
    const bool required = in_play && ballRequired(truth, rig, tracker.triangulator(), position);
    if (required) ++s.required;
    if (!result.observed) continue;
    ++s.observations;
    const double err = in_play ? (result.point.position - position).norm() : 1e9;
    if (err > 0.05) {
      ++s.false_observations;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "t %.4f in_play %d est (%.3f %.3f %.3f) truth (%.3f %.3f %.3f)", mid,
                    in_play ? 1 : 0, result.point.position.x(), result.point.position.y(),
                    result.point.position.z(), position.x(), position.y(), position.z());
      s.false_reports.emplace_back(buf);
    }
    if (required && err <= 0.02) {
      ++s.observed_required;
      s.errors_m.push_back(err);
      s.error_vectors.push_back(result.point.position - position);
      s.truths.push_back(position);
    }
  }
  return s;
}

inline double rms(const std::vector<double>& v) {
  double sq = 0.0;
  for (double x : v) sq += x * x;
  return v.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(v.size()));
}

}  // namespace tt::vision_eval
