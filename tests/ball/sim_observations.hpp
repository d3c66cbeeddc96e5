// Simulated 125 Hz camera observations of a true ball flight for the
// estimator tests: Gaussian noise, dropped frames and false detections, all
// from a fixed seed (SplitMix64 + Box-Muller, identical on every platform).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "tt/ball/trajectory.hpp"
#include "tt/core/random.hpp"
#include "tt/estimation/ball_estimator.hpp"

namespace tt::testing {

using TestRng = SplitMix64;

struct ObservationNoise {
  double sigma_m = 0.005;
  double drop_probability = 0.0;
  double outlier_probability = 0.0;
  double outlier_offset_m = 0.3;
};

struct SimObservation {
  estimation::Observation obs;
  bool outlier = false;
};

/// Observations of the true trajectory every 8 ms from `truth` (t = 0 is stamp 0).
inline std::vector<SimObservation> observe(const ball::SampledTrajectory& truth,
                                           const ObservationNoise& noise, std::uint64_t seed) {
  TestRng rng(seed);
  std::vector<SimObservation> out;
  for (const auto& sample : truth.samples) {
    const double drop = rng.uniform();
    const double outlier = rng.uniform();
    const ball::Vec3 n(rng.gaussian(), rng.gaussian(), rng.gaussian());
    const ball::Vec3 dir(rng.gaussian(), rng.gaussian(), rng.gaussian());
    if (drop < noise.drop_probability) {
      continue;
    }
    SimObservation o;
    o.obs.stamp = fromSeconds(sample.state.t);
    o.obs.position = sample.state.position + noise.sigma_m * n;
    if (outlier < noise.outlier_probability) {
      o.obs.position += noise.outlier_offset_m * dir.normalized();
      o.outlier = true;
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace tt::testing
