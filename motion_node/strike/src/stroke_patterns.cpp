#include "tt/strike/stroke_patterns.hpp"

#include "tt/core/config.hpp"

namespace tt::strike {

std::string_view toString(StrokePattern p) noexcept {
  switch (p) {
    case StrokePattern::kPushBlock:
      return "push_block";
    case StrokePattern::kChop:
      return "chop";
    case StrokePattern::kLoop:
      return "loop";
    case StrokePattern::kDrive:
      return "drive";
    case StrokePattern::kSmash:
      return "smash";
  }
  return "unknown";
}

std::optional<StrokePattern> patternFromString(std::string_view name) noexcept {
  for (StrokePattern p : kAllPatterns) {
    if (toString(p) == name) {
      return p;
    }
  }
  return std::nullopt;
}

StrokeSettings loadStrokeSettings(const std::string& path) {
  const auto root = tt::config::Reader::loadFile(path);
  StrokeSettings s;
  const auto planner = root.child("planner");
  s.net_margin_m = planner.get<double>("net_margin_m", 0.0, 0.5);
  s.target_edge_margin_m = planner.get<double>("target_edge_margin_m", 0.0, 0.5);
  const auto patterns = root.child("patterns");
  for (StrokePattern p : kAllPatterns) {
    const auto r = patterns.child(toString(p));
    PatternParams& pp = s.patterns[static_cast<std::size_t>(p)];
    pp.meaning = r.get<std::string>("meaning");
    pp.flight_time_s = r.get<double>("flight_time_s", 0.1, 2.0);
    pp.max_flight_time_s = r.get<double>("max_flight_time_s", 0.1, 3.0);
    if (pp.max_flight_time_s < pp.flight_time_s) {
      r.fail("max_flight_time_s", "must be at least flight_time_s");
    }
    pp.brush_speed = r.get<double>("brush_speed", -10.0, 10.0);
    const auto w = r.getVector<double>("angular_velocity_racket", 3);
    pp.angular_velocity_racket = Eigen::Vector3d(w[0], w[1], w[2]);
  }
  root.finish();
  return s;
}

}  // namespace tt::strike
