#include "tt/world/scoring.hpp"

namespace tt::world {

ServeOutcome scoreServe(const WorldConfig& config, const tt::kinematics::ArmModel& arm,
                        const PlannedServe& serve, const std::vector<JointSample>& joints) {
  ServeOutcome o;
  o.serve = serve.index;
  o.reachable = withinReach(arm, serve.at_stroke_plane.position, config.reach_margin_m);
  const auto window = jointWindow(joints, serve.launch.t, serve.launch.t + config.serve_interval_s);
  o.has_feedback = window.size() >= 2;
  if (!o.has_feedback) {
    o.contact.closest_approach = std::numeric_limits<double>::infinity();
    return o;
  }
  ContactSettings settings;
  settings.racket_radius = config.racket_radius_m;
  settings.racket = config.ball.racket;
  o.contact = findContact(config.ball.model, serve.launch, racketTrack(arm, window), settings);
  if (o.contact.hit) {
    o.ret = followReturn(config.ball.model, o.contact.hit->ball_out, config.target,
                         config.return_flight_limit_s);
  }
  return o;
}

}  // namespace tt::world
