// Least-squares fit of the flight and bounce coefficients to recorded
// flights: drag k_d, Magnus k_m, the bounce coefficients (linear K and b, or
// restitution and friction of the spin model) and the lab's table height,
// jointly with every flight's initial state (Gauss-Newton/Levenberg-Marquardt
// with numeric Jacobians; every flight's spin too when fitting Magnus, per-flight blocks eliminated
// by the Schur complement, Huber weights against tracker glitches).
#pragma once

#include <functional>
#include <vector>

#include "tt/ball/trajectory.hpp"
#include "tt/ball_fit/dataset.hpp"

namespace tt::ball_fit {

struct FitOptions {
  bool fit_drag = true;
  bool fit_bounce = true;
  bool fit_table_z = true;
  /// Fit a spin per flight (Magnus term with the model's k_m).
  bool fit_spin = false;
  /// Also fit k_m (only the bounce separates it from the spin magnitude).
  bool fit_magnus = false;
  /// With fit_spin and the linear bounce, also fit its spin_gain (the spin
  /// the bounce's friction impulse gives the ball).
  bool fit_spin_gain = false;
  int iterations = 12;
  double huber_m = 0.01;  ///< residuals above this get weight huber/|r|
};

struct FlightFit {
  ball::BallState initial;  ///< world frame, t = 0 at the first sample
  double rms = 0.0;         ///< m, all samples
  double rms_before_bounce = 0.0;
  double rms_after_bounce = 0.0;
};

struct FitReport {
  ball::BallModel model;  ///< with the fitted coefficients
  LabFrame frame;         ///< with the fitted table height
  std::vector<FlightFit> flights;
  double rms = 0.0;
  int iterations = 0;
};

using FitProgress = std::function<void(int iteration, double rms_m, const FitReport& current)>;

/// Fits `flights` starting from `model` and `frame`.
FitReport fitFlights(const std::vector<const Flight*>& flights, const ball::BallModel& model,
                     const LabFrame& frame, const FitOptions& options,
                     const FitProgress& progress = {});

/// Positions (world) of a flight simulated from `initial` (t relative to the
/// flight's first sample) at the sample times [first, last).
void simulateSamples(const ball::BallModel& model, const ball::BallState& initial,
                     const Flight& flight, std::size_t first, std::size_t last,
                     std::vector<Vec3>& out);

/// Fits only the state at sample `first` from samples [first, last) with the
/// model fixed (e.g. the naive reference's fit of the last 20 observations).
/// Returns false if it did not converge.
bool fitState(const ball::BallModel& model, const LabFrame& frame, const Flight& flight,
              std::size_t first, std::size_t last, ball::BallState& state);

}  // namespace tt::ball_fit
