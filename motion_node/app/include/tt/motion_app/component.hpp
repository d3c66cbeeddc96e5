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
  /// Every loop iteration: after each batch of observations, and at least
  /// every pollPeriod() (the shortest of all components').
  virtual void poll(Nanos /*now*/) noexcept {}
  /// The longest the run loop may leave this component unpolled while no
  /// observation arrives; 0: no need of its own (the loop then wakes only
  /// every MotionNodeSettings::idle_wait). A real-time guest pays for every
  /// wake-up, so components ask only for what they need.
  [[nodiscard]] virtual Nanos pollPeriod() const noexcept { return 0; }
  /// Periodic and final statistics, one or more lines.
  virtual void report(std::ostream& /*out*/) const {}
  /// Final statistics as JSON object members (`"name": {...}`, no trailing
  /// comma) for --stats-json; nothing if the component has none.
  virtual void reportJson(std::ostream& /*out*/) const {}
  /// Once, after the link stopped.
  virtual void stop() noexcept {}
};

}  // namespace tt::motion_app
