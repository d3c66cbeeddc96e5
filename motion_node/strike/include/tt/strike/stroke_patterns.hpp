// The five stroke patterns (paper section 4.4) and their parameters, loaded
// from config/strokes.yaml. A pattern fixes how the ball is sent back (its
// flight time to the landing point, hence speed and arc) and how the racket
// brushes the ball (tangential racket speed along the face, hence spin).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace tt::strike {

enum class StrokePattern { kPushBlock, kChop, kLoop, kDrive, kSmash };
inline constexpr std::array<StrokePattern, 5> kAllPatterns{
    StrokePattern::kPushBlock, StrokePattern::kChop, StrokePattern::kLoop, StrokePattern::kDrive,
    StrokePattern::kSmash};

/// Config name: push_block, chop, loop, drive, smash.
[[nodiscard]] std::string_view toString(StrokePattern p) noexcept;
[[nodiscard]] std::optional<StrokePattern> patternFromString(std::string_view name) noexcept;

struct PatternParams {
  std::string meaning;
  /// Time from racket contact to the landing point (s): the main handle on
  /// outgoing speed and arc.
  double flight_time_s = 0.5;
  /// Longest flight time the planner may use to raise the arc over the net.
  double max_flight_time_s = 0.8;
  /// Racket speed along the face's upward direction at contact (m/s):
  /// > 0 brushes up (topspin), < 0 brushes down (backspin).
  double brush_speed = 0.0;
  /// Racket angular velocity in the racket frame at contact (rad/s).
  Eigen::Vector3d angular_velocity_racket = Eigen::Vector3d::Zero();
};

struct StrokeSettings {
  /// Required clearance of the ball's lowest point above the net top (m).
  double net_margin_m = 0.05;
  /// The target must lie this far inside the opponent's half (m).
  double target_edge_margin_m = 0.05;
  std::array<PatternParams, 5> patterns{};
  [[nodiscard]] const PatternParams& params(StrokePattern p) const noexcept {
    return patterns[static_cast<std::size_t>(p)];
  }
};

/// Loads config/strokes.yaml; throws tt::config::ConfigError naming file, key, value.
StrokeSettings loadStrokeSettings(const std::string& path);

}  // namespace tt::strike
