// The plan hand-over: the reader gets the newest complete plan, never a torn
// one, and the reference source plays ready / plan / end on the motion clock.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "tt/pipeline/trajectory_mailbox.hpp"

namespace tt::pipeline {
namespace {

void fill(PlannedStroke& p, std::uint64_t id, std::size_t n) {
  p.trajectory.reset(0.0, 0.003);
  for (std::size_t i = 0; i < n; ++i)
    (void)p.trajectory.push(kinematics::JointVector::Constant(static_cast<double>(id)),
                            kinematics::JointVector::Zero());
  p.id = id;
}

TEST(TrajectoryMailbox, ReaderGetsTheNewestPublishedPlan) {
  TrajectoryMailbox box(16);
  EXPECT_EQ(box.take(), nullptr);
  fill(box.back(), 1, 4);
  box.publish();
  fill(box.back(), 2, 4);
  box.publish();
  const PlannedStroke* p = box.take();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->id, 2U);
  EXPECT_EQ(box.take(), p);  // nothing newer: the same plan
  fill(box.back(), 3, 4);
  box.publish();
  EXPECT_EQ(box.take()->id, 3U);
}

TEST(TrajectoryMailbox, ConcurrentReaderNeverSeesATornPlan) {
  TrajectoryMailbox box(64);
  std::atomic<bool> done{false};
  std::atomic<int> torn{0};
  std::atomic<std::uint64_t> last_seen{0};
  std::thread reader([&] {
    while (!done.load()) {
      const PlannedStroke* p = box.take();
      if (p == nullptr) continue;
      const double want = static_cast<double>(p->id);
      for (std::size_t i = 0; i < p->trajectory.size(); ++i)
        if (p->trajectory.position(i)[0] != want || p->trajectory.position(i)[6] != want) ++torn;
      if (p->id < last_seen.load()) ++torn;  // never goes back to an older plan
      last_seen = p->id;
    }
  });
  for (std::uint64_t id = 1; id <= 20000; ++id) {
    fill(box.back(), id, 1 + id % 60);
    box.publish();
  }
  done = true;
  reader.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(box.take()->id, 20000U);
}

TEST(PlanReferenceSource, ReadyBeforeAPlanThenItsFirstSampleThenThePlanOnTheMotionClock) {
  TrajectoryMailbox box(16);
  ManualClock clock(10 * kNanosPerSecond);
  const kinematics::JointVector ready = kinematics::JointVector::Constant(0.5);
  PlanReferenceSource source(box, clock, ready, 9 * kNanosPerMilli);
  source.begin({});
  servo::JointVector q{};
  ASSERT_TRUE(source.sample(0, q));
  EXPECT_EQ(q[3], 0.5);
  PlannedStroke& p = box.back();
  p.trajectory.reset(0.0, 0.003);
  for (int i = 0; i < 3; ++i)
    (void)p.trajectory.push(kinematics::JointVector::Constant(1.0 + i),
                            kinematics::JointVector::Zero());
  p.id = 7;
  p.start = clock.now() + 30 * kNanosPerMilli;
  box.publish();
  // Before the plan's start: its first sample (a re-plan starts where the
  // executed plan is, so this is never a jump back to ready mid-swing).
  ASSERT_TRUE(source.sample(12 * kNanosPerMilli, q));
  EXPECT_EQ(q[0], 1.0);
  EXPECT_EQ(source.takenId(), 7U);
  EXPECT_EQ(source.takenAt(), clock.now() + 3 * kNanosPerMilli);  // that cycle, minus the lead
  ASSERT_TRUE(source.sample(30 * kNanosPerMilli + 4500 * kNanosPerMicro, q));
  EXPECT_NEAR(q[2], 2.5, 1e-12);  // interpolated halfway between samples 1 and 2
  ASSERT_TRUE(source.sample(kNanosPerSecond, q));
  EXPECT_EQ(q[6], 3.0);  // held at the end
}

}  // namespace
}  // namespace tt::pipeline
