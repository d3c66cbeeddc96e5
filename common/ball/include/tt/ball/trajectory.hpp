// Event-located simulation of a ball flight: RK4 steps, with the exact time
// of table contact, net contact, floor contact and crossing of a vertical
// plane x = const found by Newton iteration on the step length (RK4 from the
// last accepted state), so event times are accurate to ~1e-9 s independent of
// the step. Allocation-free: usable on the real-time prediction path.
#pragma once

#include <limits>
#include <vector>

#include "tt/ball/bounce_model.hpp"
#include "tt/ball/flight_model.hpp"
#include "tt/ball/state.hpp"

namespace tt::ball {

/// Everything needed to simulate a flight.
struct BallModel {
  FlightParams flight{};
  TableBounceModel bounce{};
  TableGeometry table{};
  double step_s = 0.002;  ///< RK4 step; events are located exactly regardless
};

enum class FlightEvent {
  kTimeLimit,    ///< reached the requested end time
  kTableBounce,  ///< touched the table surface inside the table; bounce applied
  kNet,          ///< touched the net (flight stops there)
  kFloor,        ///< reached the floor (missed the table)
  kPlane,        ///< crossed the requested plane x = plane_x
};

struct FlyOptions {
  double t_end = std::numeric_limits<double>::infinity();
  /// Stop when x crosses this value (either direction); NaN disables.
  double plane_x = std::numeric_limits<double>::quiet_NaN();
  /// Apply the bounce model at table contact (otherwise the ball only stops there).
  bool apply_bounce = true;
  /// Treat the net as an obstacle.
  bool check_net = true;
};

/// Advances `s` to the first event (or t_end) and returns which one occurred;
/// on kTableBounce `s` is the state just after the bounce at the contact time.
FlightEvent flyToNextEvent(const BallModel& model, BallState& s, const FlyOptions& opt) noexcept;

/// One sample of a simulated true trajectory.
struct TrajectorySample {
  BallState state;
  int bounces = 0;  ///< number of table contacts before this sample
};

struct SampledTrajectory {
  std::vector<TrajectorySample> samples;
  FlightEvent end = FlightEvent::kTimeLimit;  ///< why sampling stopped early, if it did
  std::vector<BallState> bounces;             ///< states just after each table contact
};

/// Samples the true trajectory from `initial` every 1/rate_hz seconds for
/// `duration_s` (first sample at initial.t), stopping early at the net or the
/// floor. Start-up/tool use (allocates).
SampledTrajectory sampleTrajectory(const BallModel& model, const BallState& initial, double rate_hz,
                                   double duration_s);

}  // namespace tt::ball
