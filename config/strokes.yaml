# Stroke patterns for the return planner (motion_node/strike, paper section
# 4.4: "push-block, chop, loop, and smash ... by designating various linear and
# angular velocity and location of the racket at the stroke plane"; drive is
# the flat counter-hit between them). Loaded by tt::strike::loadStrokeSettings.
#
# Each pattern fixes
#   flight_time_s       time from racket contact to the landing point: the
#                       handle on outgoing speed (short = fast and flat);
#   max_flight_time_s   the planner lengthens the flight (higher arc) up to
#                       this while the net margin is not met;
#   brush_speed         racket speed along the face's upward direction at
#                       contact, m/s: > 0 brushes up (topspin), < 0 down
#                       (backspin); with the rubber friction of config/ball.yaml
#                       this sets the outgoing spin (about 0.6 brush / r);
#   angular_velocity_racket  racket angular velocity in the racket frame
#                       (x up the face, z the face normal), rad/s: the wrist
#                       turn through the ball (the paper's loop: about 4.8 rad/s).
# Speeds and spins per pattern follow typical rally values (speed 4-12 m/s,
# spin up to ~150 rad/s for loops).

planner:
  # Lowest ball bottom over the net top (m).
  net_margin_m: 0.05
  # Targets must lie at least this far inside the opponent's half (m).
  target_edge_margin_m: 0.05

patterns:
  push_block:
    meaning: "block or push: short controlled return, slow, almost no spin, closed racket"
    flight_time_s: 0.55
    max_flight_time_s: 0.9
    brush_speed: 0.3
    angular_velocity_racket: [0.0, 0.0, 0.0]
  chop:
    meaning: "defensive chop: racket brushes down under the ball, slow low ball with heavy backspin"
    flight_time_s: 0.6
    max_flight_time_s: 0.95
    brush_speed: -3.0
    angular_velocity_racket: [0.0, 2.0, 0.0]
  loop:
    meaning: "loop: racket brushes up fast over the ball, high arc and heavy topspin"
    flight_time_s: 0.5
    max_flight_time_s: 0.8
    brush_speed: 5.0
    angular_velocity_racket: [0.0, -4.0, 0.0]
  drive:
    meaning: "drive: flat counter-hit at medium speed with moderate topspin"
    flight_time_s: 0.38
    max_flight_time_s: 0.6
    brush_speed: 1.8
    angular_velocity_racket: [0.0, -1.5, 0.0]
  smash:
    meaning: "smash: fastest, flattest return with little spin"
    flight_time_s: 0.27
    max_flight_time_s: 0.45
    brush_speed: 0.5
    angular_velocity_racket: [0.0, -1.0, 0.0]
