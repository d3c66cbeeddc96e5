// Ball state estimator: an extended Kalman filter on position, velocity and
// spin whose prediction step is the physical model itself (drag, Magnus,
// table bounce with its saltation matrix), so bounces are
// segmented by the model and confirmed by the following observations.
// Outliers are rejected by a Mahalanobis gate; a run of rejections (the ball
// did something the model did not predict, or a new ball) restarts the track
// from the rejected observations. Every accepted observation re-predicts the
// stroke point. All storage is fixed-size: update() never allocates.
#pragma once

#include <array>
#include <cstdint>

#include "tt/ball/config.hpp"
#include "tt/core/time.hpp"
#include "tt/estimation/stroke_prediction.hpp"

namespace tt::estimation {

struct Observation {
  Nanos stamp = 0;  ///< capture time (motion clock)
  ball::Vec3 position = ball::Vec3::Zero();
};

enum class UpdateResult {
  kAccepted,        ///< filtered into the estimate
  kRejected,        ///< outside the gate: ignored (counted)
  kTrackStarting,   ///< first observation of a track, waiting for a second
  kTrackStarted,    ///< estimate initialised from two observations
  kTrackRestarted,  ///< too many rejections or a gap: restarted from recent observations
  kOutOfOrder,      ///< older than the estimate: ignored
};

[[nodiscard]] std::string_view toString(UpdateResult r) noexcept;

struct BallEstimate {
  bool valid = false;
  ball::BallState state{};  ///< t in seconds since `epoch`
  Mat9 covariance = Mat9::Identity();
  Nanos epoch = 0;  ///< stamp of the track's first observation
  /// Which ball: a new id per new ball, kept when a track restarts on the same
  /// ball (a bounce the model got wrong), so a planner does not take the
  /// restarted track for another ball.
  std::uint64_t ball_id = 0;
  int bounces = 0;        ///< table bounces the track went through
  int robot_bounces = 0;  ///< of which on the robot's half (x > 0)
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  std::uint64_t restarts = 0;
  [[nodiscard]] Nanos stampOf(double t) const noexcept { return epoch + fromSeconds(t); }
};

/// What the online estimation has learned: carried from one estimator to
/// another of the same configuration, as a motion node's day of play spans
/// many tracks (and tools that build a pipeline per ball can carry it too).
struct LearnedBallModel {
  ball::TableBounceModel bounce{};
  int bounces_learned = 0;  ///< 0: nothing learned, adopt() keeps the configured law
  double drag_kd = 0.0;     ///< 1/m
  int drags_learned = 0;    ///< 0: adopt() keeps the configured drag
};

class BallEstimator {
 public:
  BallEstimator(const ball::BallModel& model, const ball::EstimatorSettings& settings);

  /// Filters one observation and re-predicts the stroke point. noexcept,
  /// allocation-free.
  UpdateResult update(const Observation& obs) noexcept;

  /// Forgets the track.
  void reset() noexcept;

  [[nodiscard]] const BallEstimate& estimate() const noexcept { return estimate_; }
  /// Stroke point predicted after the latest accepted observation.
  [[nodiscard]] const StrokePrediction& prediction() const noexcept { return prediction_; }
  /// Re-predicts to another plane (same model and uncertainty).
  [[nodiscard]] StrokePrediction predictToPlane(double plane_x) const noexcept;
  /// Predicted path through the planes of `request` (same model and
  /// uncertainty; the track's robot-side bounces replace
  /// request.robot_bounces_seen). kNoTrack without an estimate.
  [[nodiscard]] PredictedPath predictPath(const PathRequest& request) const noexcept;

  /// The model in use: the configured one, with the bounce law learned so
  /// far when settings().online_bounce_rate > 0, and the drag learned by the
  /// tracks before this one (settings().online_drag_rate > 0).
  [[nodiscard]] const ball::BallModel& model() const noexcept { return model_; }
  /// Bounces measured by the online bounce estimation so far.
  [[nodiscard]] int bouncesLearned() const noexcept { return bounces_learned_; }
  /// Flights measured by the online drag estimation so far.
  [[nodiscard]] int dragsLearned() const noexcept { return drags_learned_; }
  [[nodiscard]] LearnedBallModel learned() const noexcept {
    return {model_.bounce, bounces_learned_, learned_drag_, drags_learned_};
  }
  /// Continues from what another estimator learned: its bounce law and drag,
  /// kept within the same bounds of the configured ones as the learning
  /// itself. Takes only what this estimator's settings learn online.
  void adopt(const LearnedBallModel& learned) noexcept;
  [[nodiscard]] const ball::EstimatorSettings& settings() const noexcept { return settings_; }

 private:
  static constexpr int kRecent = 8;
  /// A restart whose first state lies this close to the old track's is the same ball.
  static constexpr double kSameBallDistance = 0.3;
  /// Both tracks this close above the table (ball centre above r): a bounce between them.
  static constexpr double kBounceWindowHeight = 0.15;
  /// Online bounce: observations needed on each side of a bounce before it is
  /// measured, and how far the learned law may leave the configured one.
  static constexpr int kBounceSideObservations = 6;
  static constexpr double kMaxBounceChange = 0.15;
  /// Online drag: the track's first observations are skipped (the velocity
  /// is still settling), the measured flight must last this long, and the
  /// learned k_D stays within this share of the configured one.
  static constexpr int kDragSettleObservations = 12;
  static constexpr double kDragMinSpan = 0.15;
  static constexpr double kMaxDragChange = 0.3;

  void startFrom(const Observation& first, const Observation& second) noexcept;
  void propagate(double t) noexcept;
  void repredict() noexcept;
  void remember(const Observation& obs) noexcept;
  void carryBounces(const ball::BallState& old, int old_bounces, int old_robot_bounces,
                    std::uint64_t old_ball_id) noexcept;
  void learnBounce() noexcept;
  void trackDrag(bool crossed_bounce) noexcept;
  void learnDrag() noexcept;

  ball::BallModel model_;
  ball::EstimatorSettings settings_;
  BallEstimate estimate_{};
  StrokePrediction prediction_{};
  bool have_first_ = false;
  Observation first_{};
  int consecutive_rejections_ = 0;
  std::uint64_t last_ball_id_ = 0;
  std::array<Observation, kRecent> rejected_{};  // ring of the latest rejected observations
  // Online bounce estimation: the configured law, the track's last bounce.
  ball::TableBounceModel configured_bounce_{};
  ball::Vec3 bounce_in_ = ball::Vec3::Zero();  // velocity just before it (filtered)
  ball::Vec3 bounce_spin_in_ = ball::Vec3::Zero();
  double bounce_t_ = 0.0;
  int observations_before_bounce_ = 0;
  int observations_after_bounce_ = -1;  // -1: no bounce to measure
  int bounces_learned_ = 0;
  // Online drag: the filtered speed along the flight since the settled start,
  // integrals of |v|^2 and v_z/|v| over it (trapezoids between updates).
  struct DragSegment {
    int observations = 0;
    bool active = false;
    double t0 = 0.0, speed0 = 0.0;
    double last_t = 0.0, last_speed = 0.0, last_vz = 0.0;
    double speed2_integral = 0.0, vz_integral = 0.0;
  };
  DragSegment drag_{};
  double configured_drag_ = 0.0;
  double learned_drag_ = 0.0;  ///< taken into the model at the next track's start
  int drags_learned_ = 0;
};

}  // namespace tt::estimation
