#include "tt/strike/return_planner.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "tt/geometry/euler_zyz.hpp"

namespace tt::strike {

using ball::Vec3;

std::string_view toString(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kTargetOffTable:
      return "target-off-table";
    case PlanStatus::kNetUnclearable:
      return "net-unclearable";
    case PlanStatus::kNoConvergence:
      return "no-convergence";
    case PlanStatus::kInvalidInput:
      return "invalid-input";
  }
  return "unknown";
}

namespace {

// Pure flight (no events) for exactly `duration`, recording the height of the
// ball centre where it crosses x = 0 (the net plane).
struct FlightEnd {
  Vec3 position;
  double z_at_net;
};

FlightEnd flyFor(const ball::BallModel& m, const Vec3& p0, const Vec3& v0, const Vec3& spin,
                 double duration) noexcept {
  ball::BallState s;
  s.position = p0;
  s.velocity = v0;
  s.spin = spin;
  double z_at_net = std::numeric_limits<double>::quiet_NaN();
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / m.step_s)));
  const double h = duration / steps;
  for (int i = 0; i < steps; ++i) {
    const ball::BallState prev = s;
    ball::rk4Step(m.flight, s, h);
    if (prev.position.x() > 0.0 && s.position.x() <= 0.0) {
      const double f = prev.position.x() / (prev.position.x() - s.position.x());
      // Cubic Hermite in x would be finer; linear over one 2 ms step is < 0.1 mm.
      z_at_net = prev.position.z() + f * (s.position.z() - prev.position.z());
    }
  }
  return {s.position, z_at_net};
}

// Outgoing velocity landing at `target` (z = ball radius) after `duration`.
// `jac` / `have_jac` carry the Jacobian between calls: it changes little
// between the nearby problems one plan solves.
bool solveOutgoing(const ball::BallModel& m, const Vec3& p0, const Vec3& spin, const Vec3& target,
                   double duration, Vec3& v, double& z_at_net, Eigen::Matrix3d& jac,
                   bool& have_jac) noexcept {
  for (int iter = 0; iter < 20; ++iter) {
    const FlightEnd end = flyFor(m, p0, v, spin, duration);
    const Vec3 r = end.position - target;
    z_at_net = end.z_at_net;
    if (r.norm() < 1e-5) {
      return true;
    }
    if (!have_jac || iter % 4 == 3) {  // chord Newton, refreshed every 4 iterations
      // Forward differences; reused between refreshes (chord Newton).
      for (int k = 0; k < 3; ++k) {
        Vec3 dv = v;
        dv[k] += 1e-4;
        jac.col(k) = (flyFor(m, p0, dv, spin, duration).position - end.position) / 1e-4;
      }
      have_jac = true;
    }
    const Vec3 step = jac.partialPivLu().solve(r);
    if (!step.allFinite()) {
      return false;
    }
    v -= step;
  }
  return false;
}

// The face's upward direction: world up projected onto the face plane.
Vec3 faceUp(const Vec3& n) noexcept {
  Vec3 up = Vec3::UnitZ() - n.z() * n;
  if (up.norm() < 1e-6) {
    up = Vec3::UnitX() - n.x() * n;  // face horizontal: pick the +x direction
  }
  return up.normalized();
}

// Racket frame from the face normal: x along the face's upward direction.
Eigen::Matrix3d racketFrame(const Vec3& n) noexcept {
  const Vec3 up = faceUp(n);
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  r.col(0) = up;
  r.col(1) = n.cross(up);
  r.col(2) = n;
  return r;
}

Vec3 normalFromParams(const Vec3& n0, const Vec3& e1, const Vec3& e2, double a, double b) {
  return (n0 + a * e1 + b * e2).normalized();
}

struct RacketSolution {
  Vec3 normal = Vec3::UnitX();
  Vec3 velocity = Vec3::Zero();
  Vec3 spin_out = Vec3::Zero();
};

// Racket normal and velocity (normal speed solved, brush speed given) that
// produce v_out from the incoming ball.
bool solveRacket(const ball::BallModel& m, const ball::RacketParams& racket,
                 const ball::BallState& in, const Vec3& v_out, double brush,
                 RacketSolution& sol) noexcept {
  const double e = racket.impact.restitution;
  const double r = m.table.ball_radius;
  const Vec3 dv = v_out - in.velocity;
  if (dv.norm() < 1e-9) {
    return false;
  }
  const Vec3 n0 = dv.normalized();  // frictionless answer
  const Vec3 e1 = faceUp(n0);
  const Vec3 e2 = n0.cross(e1);
  auto racketVelocity = [&](const Vec3& n, double vn) { return Vec3(vn * n + brush * faceUp(n)); };
  auto outgoing = [&](const Eigen::Vector3d& x, Vec3& spin) {
    const Vec3 n = normalFromParams(n0, e1, e2, x[0], x[1]);
    Vec3 v = in.velocity;
    spin = in.spin;
    ball::racketRebound(racket, r, n, racketVelocity(n, x[2]), v, spin);
    return v;
  };
  // Unknowns: normal tilt (a, b) and the racket's normal speed.
  Eigen::Vector3d x(0.0, 0.0, (v_out.dot(n0) + e * in.velocity.dot(n0)) / (1.0 + e));
  Vec3 spin = Vec3::Zero();
  for (int iter = 0; iter < 30; ++iter) {
    const Vec3 res = outgoing(x, spin) - v_out;
    if (res.norm() < 1e-9) {
      sol.normal = normalFromParams(n0, e1, e2, x[0], x[1]);
      sol.velocity = racketVelocity(sol.normal, x[2]);
      sol.spin_out = spin;
      return true;
    }
    Eigen::Matrix3d jac = Eigen::Matrix3d::Zero();
    Vec3 unused = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d xp = x;
      xp[k] += 1e-7;
      jac.col(k) = (outgoing(xp, unused) - v_out - res) / 1e-7;
    }
    const Eigen::Vector3d step = jac.partialPivLu().solve(res);
    if (!step.allFinite()) {
      return false;
    }
    // Damp large tilt steps: the model is piecewise (sliding vs rolling).
    const double scale = std::min(1.0, 0.3 / std::max(1e-12, step.head<2>().norm()));
    x -= scale * step;
  }
  return false;
}

}  // namespace

ReturnPlanner::ReturnPlanner(const ball::BallModel& model, const ball::RacketParams& racket,
                             const StrokeSettings& settings)
    : model_(model), racket_(racket), settings_(settings) {}

StrikePlan ReturnPlanner::plan(const PlanRequest& req) const noexcept {
  StrikePlan out;
  const ball::BallState& in = req.incoming;
  if (!in.position.allFinite() || !in.velocity.allFinite() || !in.spin.allFinite() ||
      !req.target.allFinite() || in.velocity.x() <= 0.0) {
    out.status = PlanStatus::kInvalidInput;
    return out;
  }
  const ball::TableGeometry& table = model_.table;
  const double edge = settings_.target_edge_margin_m;
  if (!(req.target.x() < -edge && req.target.x() > -table.halfLength() + edge &&
        std::abs(req.target.y()) < table.halfWidth() - edge)) {
    out.status = PlanStatus::kTargetOffTable;
    return out;
  }
  const PatternParams& pattern = settings_.params(req.pattern);
  const Vec3 target(req.target.x(), req.target.y(), table.ball_radius);
  const double required_z = table.net_height + table.ball_radius + settings_.net_margin_m;

  Vec3 spin_out = Vec3::Zero();
  RacketSolution racket{};
  double duration = pattern.flight_time_s;
  Vec3 v_out = Vec3::Zero();
  double z_at_net = 0.0;
  bool converged = false;
  Eigen::Matrix3d jac = Eigen::Matrix3d::Zero();
  bool have_jac = false;
  const double g = model_.flight.gravity;
  // Drag-free ballistic start; later iterations warm-start from the last answer.
  v_out = (target - in.position) / duration + Vec3(0, 0, 0.5 * g * duration);
  for (int outer = 0; outer < 6; ++outer) {
    // 1. Outgoing velocity; raise the arc (longer flight) until it clears the net.
    bool flight_ok = false;
    double failing = 0.0;  // longest flight time known not to clear the net
    for (;;) {
      if (!solveOutgoing(model_, in.position, spin_out, target, duration, v_out, z_at_net, jac,
                         have_jac)) {
        out.status = PlanStatus::kNoConvergence;
        return out;
      }
      if (z_at_net >= required_z) {
        flight_ok = true;
        break;
      }
      if (duration >= pattern.max_flight_time_s - 1e-9) {
        break;
      }
      failing = duration;
      duration = std::min(pattern.max_flight_time_s, duration + 0.05);
    }
    if (flight_ok && failing > 0.0) {
      // Shortest clearing flight to ~3 ms: keeps fast patterns fast.
      double passing = duration;
      Vec3 v_pass = v_out;
      double z_pass = z_at_net;
      for (int i = 0; i < 4; ++i) {
        const double mid = 0.5 * (failing + passing);
        Vec3 v = v_pass;
        double z = 0.0;
        if (!solveOutgoing(model_, in.position, spin_out, target, mid, v, z, jac, have_jac)) {
          break;
        }
        if (z >= required_z) {
          passing = mid;
          v_pass = v;
          z_pass = z;
        } else {
          failing = mid;
        }
      }
      duration = passing;
      v_out = v_pass;
      z_at_net = z_pass;
    }
    if (!flight_ok) {
      out.status = PlanStatus::kNetUnclearable;
      return out;
    }
    // 2. Racket that produces v_out.
    if (!solveRacket(model_, racket_, in, v_out, pattern.brush_speed, racket)) {
      out.status = PlanStatus::kNoConvergence;
      return out;
    }
    // 3. Spin consistency (only matters with the Magnus term).
    const double spin_change = (racket.spin_out - spin_out).norm();
    spin_out = racket.spin_out;
    if (model_.flight.magnus_km == 0.0 || spin_change < 1e-3) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    out.status = PlanStatus::kNoConvergence;
    return out;
  }

  out.status = PlanStatus::kOk;
  out.stroke_time = in.t;
  out.contact_normal = racket.normal;
  out.racket_rotation = racketFrame(racket.normal);
  (void)tt::geometry::zyzFromRotation(out.racket_rotation, out.racket_euler_zyz);
  // The ball touches the face at its centre: the face centre is one radius
  // from the ball centre, against the normal.
  out.racket_position = in.position - table.ball_radius * racket.normal;
  out.racket_velocity = racket.velocity;
  out.racket_angular_velocity = out.racket_rotation * pattern.angular_velocity_racket;
  out.outgoing_velocity = v_out;
  out.outgoing_spin = spin_out;
  out.landing_point = target;
  out.landing_time = in.t + duration;
  out.flight_time_s = duration;
  out.net_clearance_m = z_at_net - table.ball_radius - table.net_height;
  return out;
}

ball::FlightEvent simulateReturn(const ball::BallModel& model, const ball::RacketParams& racket,
                                 const ball::BallState& incoming, const StrikePlan& plan,
                                 ball::BallState& first_event, double& net_clearance) noexcept {
  ball::BallState s = incoming;
  ball::racketRebound(racket, model.table.ball_radius, plan.contact_normal, plan.racket_velocity,
                      s.velocity, s.spin);
  net_clearance = std::numeric_limits<double>::quiet_NaN();
  ball::FlyOptions opt;
  opt.t_end = incoming.t + 3.0;
  opt.plane_x = 0.0;  // stop at the net plane to measure the clearance
  opt.check_net = true;
  opt.apply_bounce = false;
  for (;;) {
    const ball::FlightEvent ev = ball::flyToNextEvent(model, s, opt);
    if (ev == ball::FlightEvent::kPlane) {
      net_clearance = s.position.z() - model.table.ball_radius - model.table.net_height;
      opt.plane_x = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    first_event = s;
    return ev;
  }
}

}  // namespace tt::strike
