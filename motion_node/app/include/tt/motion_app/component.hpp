// A part of motion_node driven by its run loop (later: the ball pipeline, the
// servo loop over CAN). Components are called from the run loop's thread only.
#pragma once

#include <ostream>
#include <string>

#include "tt/core/time.hpp"
#include "tt/link/delivered.hpp"

namespace tt::motion_app {

class Component {
 public:
  virtual ~Component() = default;
  [[nodiscard]] virtual const char* name() const noexcept = 0;
  /// Once, before the link starts. May throw (start-up errors).
  virtual void start() {}
  /// Each accepted observation, capture time already in the motion clock.
  virtual void onObservation(const link::DeliveredObservation& /*observation*/) noexcept {}
  /// Every loop iteration (at least every MotionNodeSettings::poll_interval).
  virtual void poll(Nanos /*now*/) noexcept {}
  /// Periodic and final statistics, one or more lines.
  virtual void report(std::ostream& /*out*/) const {}
  /// Final statistics as JSON object members (`"name": {...}`, no trailing
  /// comma) for --stats-json; nothing if the component has none.
  virtual void reportJson(std::ostream& /*out*/) const {}
  /// Once, after the link stopped.
  virtual void stop() noexcept {}
};

}  // namespace tt::motion_app
