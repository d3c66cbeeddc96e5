// motion_node's application: the link consumer, an optional recorder, the
// components (ball pipeline, servo, ... added by later issues) and one run
// loop reading the mailbox, printing what arrived and the link statistics.
#pragma once

#include <atomic>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "tt/core/time.hpp"
#include "tt/link/consumer.hpp"
#include "tt/link/link_config.hpp"
#include "tt/link/track_file.hpp"
#include "tt/motion_app/component.hpp"

namespace tt::motion_app {

struct MotionNodeSettings {
  link::ConsumerConfig link;
  std::string record_path;        ///< empty: no recording
  std::string stats_json_path;    ///< empty: none; else the final statistics as JSON
  double duration_s = 0.0;        ///< 0: until stop is requested
  double stats_interval_s = 1.0;  ///< 0: only at exit
  int print_every = 25;           ///< print every Nth observation; 0: none
  /// The run loop's longest sleep when no component asks to be polled
  /// sooner: how late the duration, the periodic statistics and a stop
  /// request may be noticed.
  Nanos idle_wait = 100 * kNanosPerMilli;
};

class MotionNode {
 public:
  /// `out` receives the human-readable lines (stdout in main).
  MotionNode(MotionNodeSettings settings, const Clock& clock, std::ostream& out);
  ~MotionNode();

  void addComponent(std::unique_ptr<Component> component);
  [[nodiscard]] link::Consumer& consumer() noexcept { return consumer_; }

  /// Starts components and the link, loops until `stop` is set or the
  /// duration elapsed, then stops everything and prints the final report.
  /// Throws only at start-up (e.g. the port is taken).
  void run(const std::atomic<bool>& stop);

  /// How long the run loop sleeps between polls with no observation: the
  /// shortest pollPeriod() of the components, at most idle_wait.
  [[nodiscard]] Nanos pollWait() const noexcept;

  /// Statistics lines (link, clock offset per producer, recorder, components).
  void report(std::ostream& out) const;
  /// The same as one JSON object (link, producers, components' reportJson).
  void reportJson(std::ostream& out) const;
  /// Observations handled so far (readable from any thread).
  [[nodiscard]] std::uint64_t received() const noexcept {
    return received_.load(std::memory_order_relaxed);
  }

 private:
  void handle(const link::DeliveredObservation& item);

  MotionNodeSettings settings_;
  const Clock& clock_;
  std::ostream& out_;
  link::Consumer consumer_;
  std::unique_ptr<link::TrackRecorder> recorder_;
  std::vector<std::unique_ptr<Component>> components_;
  std::vector<link::DeliveredObservation> batch_;
  std::atomic<std::uint64_t> received_{0};
  link::DeliveredObservation last_{};
};

}  // namespace tt::motion_app
