#include "tt/ball/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace tt::ball {
namespace {

// Which coordinate an event watches and the level it crosses.
struct Crossing {
  int axis;
  double level;
};

double component(const BallState& s, int axis) {
  return s.position[axis];
}
double rate(const BallState& s, int axis) {
  return s.velocity[axis];
}

// Time tau in (0, h] at which the RK4 trajectory from `start` crosses
// `c.level`, by Newton iteration on the step length (RK4 from the last
// accepted state is the solution the integrator itself defines).
double locate(const FlightParams& p, const BallState& start, const BallState& end, double h,
              const Crossing& c) {
  const double f0 = component(start, c.axis) - c.level;
  const double f1 = component(end, c.axis) - c.level;
  double tau = h * f0 / (f0 - f1);
  for (int i = 0; i < 12; ++i) {
    BallState probe = start;
    rk4Step(p, probe, tau);
    const double f = component(probe, c.axis) - c.level;
    const double df = rate(probe, c.axis);
    if (df == 0.0) {
      break;
    }
    const double next = std::clamp(tau - f / df, 0.0, h);
    const bool done = std::abs(next - tau) < 1e-13;
    tau = next;
    if (done) {
      break;
    }
  }
  return tau;
}

bool crosses(const BallState& a, const BallState& b, const Crossing& c) {
  const double fa = component(a, c.axis) - c.level;
  const double fb = component(b, c.axis) - c.level;
  return fa != 0.0 && ((fa > 0.0 && fb <= 0.0) || (fa < 0.0 && fb >= 0.0));
}

}  // namespace

FlightEvent flyToNextEvent(const BallModel& model, BallState& s, const FlyOptions& opt) noexcept {
  const TableGeometry& table = model.table;
  const double r = table.ball_radius;
  const Crossing surface{2, r};
  const Crossing floor{2, table.floor_z + r};
  const Crossing net{0, 0.0};
  const bool watch_plane = !std::isnan(opt.plane_x);
  const Crossing plane{0, watch_plane ? opt.plane_x : 0.0};

  for (;;) {
    const double h = std::min(model.step_s, opt.t_end - s.t);
    if (!(h > 1e-12)) {
      return FlightEvent::kTimeLimit;
    }
    BallState trial = s;
    rk4Step(model.flight, trial, h);

    // Earliest event within this step.
    double best_tau = h + 1.0;
    FlightEvent best = FlightEvent::kTimeLimit;
    auto consider = [&](const Crossing& c, FlightEvent kind, auto&& accept) {
      if (!crosses(s, trial, c)) {
        return;
      }
      const double tau = locate(model.flight, s, trial, h, c);
      if (tau < best_tau) {
        BallState at = s;
        rk4Step(model.flight, at, tau);
        if (accept(at)) {
          best_tau = tau;
          best = kind;
        }
      }
    };
    // Table contact only from above, inside the surface.
    if (s.velocity.z() < 0.0 || trial.velocity.z() < 0.0) {
      consider(surface, FlightEvent::kTableBounce, [&](const BallState& at) {
        return at.velocity.z() < 0.0 && table.onTable(at.position.x(), at.position.y());
      });
    }
    consider(floor, FlightEvent::kFloor, [](const BallState&) { return true; });
    if (opt.check_net) {
      consider(net, FlightEvent::kNet, [&](const BallState& at) {
        return at.position.z() < table.net_height + r && at.position.z() > -r &&
               std::abs(at.position.y()) <= table.halfWidth() + table.net_overhang;
      });
    }
    if (watch_plane) {
      consider(plane, FlightEvent::kPlane, [](const BallState&) { return true; });
    }

    if (best == FlightEvent::kTimeLimit) {
      s = trial;
      if (opt.t_end - s.t < 1e-12) {
        s.t = opt.t_end;
        return FlightEvent::kTimeLimit;
      }
      continue;
    }
    const double t0 = s.t;
    rk4Step(model.flight, s, best_tau);
    s.t = t0 + best_tau;
    if (best == FlightEvent::kTableBounce && opt.apply_bounce) {
      s.position.z() = r;
      model.bounce.apply(s, r);
    }
    return best;
  }
}

SampledTrajectory sampleTrajectory(const BallModel& model, const BallState& initial, double rate_hz,
                                   double duration_s) {
  SampledTrajectory out;
  const auto count = static_cast<std::size_t>(std::floor(duration_s * rate_hz + 1e-9)) + 1;
  out.samples.reserve(count);
  BallState s = initial;
  int bounces = 0;
  FlyOptions opt;
  for (std::size_t k = 0; k < count; ++k) {
    opt.t_end = initial.t + static_cast<double>(k) / rate_hz;
    for (;;) {
      const FlightEvent ev = flyToNextEvent(model, s, opt);
      if (ev == FlightEvent::kTimeLimit) {
        break;
      }
      if (ev == FlightEvent::kTableBounce) {
        ++bounces;
        out.bounces.push_back(s);
        continue;
      }
      out.end = ev;
      return out;
    }
    out.samples.push_back({s, bounces});
  }
  return out;
}

}  // namespace tt::ball
