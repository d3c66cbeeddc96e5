// motion_node's run loop wakes only as often as its components ask
// (Component::pollPeriod), so an idle node costs a real-time guest almost no
// wake-ups, and still ends on its duration and on a stop request.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <sstream>
#include <thread>

#include "tt/motion_app/motion_node.hpp"

namespace tt::motion_app {
namespace {

class CountingComponent final : public Component {
 public:
  CountingComponent(Nanos period, std::atomic<int>& polls) : period_(period), polls_(polls) {}
  [[nodiscard]] const char* name() const noexcept override { return "counting"; }
  [[nodiscard]] Nanos pollPeriod() const noexcept override { return period_; }
  void poll(Nanos /*now*/) noexcept override { polls_.fetch_add(1); }

 private:
  Nanos period_;
  std::atomic<int>& polls_;
};

MotionNodeSettings quietSettings(double duration_s) {
  MotionNodeSettings s;
  s.link.port = 0;
  s.stats_interval_s = 0;
  s.print_every = 0;
  s.duration_s = duration_s;
  return s;
}

TEST(MotionNodeLoop, WaitIsTheShortestComponentPeriodCappedByTheIdleWait) {
  MonotonicClock clock;
  std::ostringstream out;
  MotionNode node(quietSettings(0), clock, out);
  EXPECT_EQ(node.pollWait(), 100 * kNanosPerMilli);  // nobody asks: the idle wait
  std::atomic<int> polls{0};
  node.addComponent(std::make_unique<CountingComponent>(0, polls));
  EXPECT_EQ(node.pollWait(), 100 * kNanosPerMilli);  // 0 asks for nothing
  node.addComponent(std::make_unique<CountingComponent>(20 * kNanosPerMilli, polls));
  node.addComponent(std::make_unique<CountingComponent>(kNanosPerMilli, polls));
  EXPECT_EQ(node.pollWait(), kNanosPerMilli);
  node.addComponent(std::make_unique<CountingComponent>(kNanosPerSecond, polls));
  EXPECT_EQ(node.pollWait(), kNanosPerMilli);  // longer than the idle wait: capped

  MotionNodeSettings tiny = quietSettings(0);
  tiny.idle_wait = 0;  // a 0 wait would spin: at least 1 ms
  MotionNode spinning(tiny, clock, out);
  EXPECT_EQ(spinning.pollWait(), kNanosPerMilli);
}

TEST(MotionNodeLoop, IdleNodeWakesAtMostOncePerIdleWait) {
  MonotonicClock clock;
  std::ostringstream out;
  MotionNode node(quietSettings(0.35), clock, out);
  std::atomic<int> polls{0};
  node.addComponent(std::make_unique<CountingComponent>(0, polls));
  const std::atomic<bool> stop{false};
  node.run(stop);  // returns on its duration
  // 0.35 s at one wake-up per 100 ms; the old loop woke every millisecond.
  // (A loaded machine only makes it fewer.)
  EXPECT_LE(polls.load(), 5);
  EXPECT_GE(polls.load(), 1);
  EXPECT_NE(out.str().find("motion_node: final statistics"), std::string::npos);
}

TEST(MotionNodeLoop, ComponentAskingFor5MsIsPolledAtMostThatOften) {
  MonotonicClock clock;
  std::ostringstream out;
  MotionNode node(quietSettings(0.2), clock, out);
  std::atomic<int> polls{0};
  node.addComponent(std::make_unique<CountingComponent>(5 * kNanosPerMilli, polls));
  const std::atomic<bool> stop{false};
  node.run(stop);
  EXPECT_LE(polls.load(), 200 / 5 + 2);  // never more often than asked
  EXPECT_GE(polls.load(), 1);
}

TEST(MotionNodeLoop, StopRequestEndsAnUnlimitedRun) {
  MonotonicClock clock;
  std::ostringstream out;
  MotionNode node(quietSettings(0), clock, out);  // no duration
  std::atomic<int> polls{0};
  node.addComponent(std::make_unique<CountingComponent>(0, polls));
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    while (polls.load() < 1) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    stop.store(true);
  });
  node.run(stop);
  stopper.join();
  EXPECT_TRUE(stop.load());
  EXPECT_NE(out.str().find("motion_node: final statistics"), std::string::npos);
}

}  // namespace
}  // namespace tt::motion_app
