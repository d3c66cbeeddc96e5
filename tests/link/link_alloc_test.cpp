// The link's per-message paths allocate nothing: publish() on the caller's
// thread, the producer's and the consumer's I/O threads (encode, send,
// receive, decode, validate, clock conversion, mailbox), with heartbeats and
// clock-sync pings flowing at the same time. tt_alloc_counter counts malloc,
// calloc, realloc and new of every thread of the process.
#include <gtest/gtest.h>

#include <thread>

#include "tt/link/consumer.hpp"
#include "tt/link/producer.hpp"
#include "tt/testing/alloc_counter.hpp"
#include "wait_for.hpp"

namespace {

using tt::Nanos;

using tt::testing::waitFor;

TEST(LinkAllocation, PublishAndDeliverOnBothIoThreadsAllocateNothingPerMessage) {
  tt::MonotonicClock clock;
  tt::link::ConsumerConfig cc;
  cc.port = 0;
  cc.heartbeat_interval = 5 * tt::kNanosPerMilli;  // many heartbeats and pings in the region
  cc.clock_sync_interval = 5 * tt::kNanosPerMilli;
  cc.log_interval = 0;
  tt::link::Consumer consumer(cc, clock);
  consumer.start();
  tt::link::ProducerConfig pc;
  pc.port = consumer.port();
  pc.heartbeat_interval = 5 * tt::kNanosPerMilli;
  tt::link::Producer producer(pc, clock);
  producer.start();
  ASSERT_TRUE(waitFor([&] { return producer.ready(); }));
  // The session is set up (hello, first pings) before the measured region:
  // allocations at connection time are allowed, per message they are not.
  ASSERT_TRUE(waitFor([&] {
    const auto s = consumer.stats();
    return !s.peers.empty() && s.peers[0].clock_valid;
  }));
  const std::uint64_t pings_before = producer.stats().pings_answered;
  const std::uint64_t heartbeats_before = producer.stats().heartbeats_received;

  const auto observation = [&](std::uint64_t seq) {
    tt::wire::Observation o;
    o.sequence = seq;
    o.capture_time = clock.now();
    o.position_m = {-1.0, 0.2, 0.3};
    o.num_centres = 2;
    o.centres[0] = {0, 512.0, 300.0};
    o.centres[1] = {1, 520.0, 301.0};
    return o;
  };
  // The first observations grow the kept messages' repeated fields once
  // (each side's image centres): warm-up, outside the region.
  constexpr std::uint64_t kWarmUp = 5;
  tt::link::DeliveredObservation d;
  for (std::uint64_t seq = 1; seq <= kWarmUp; ++seq) {
    ASSERT_EQ(producer.publish(observation(seq)), tt::link::PublishResult::kQueued);
    ASSERT_TRUE(consumer.mailbox().waitPop(d, 2 * tt::kNanosPerSecond));
  }
  // ...and the first heartbeat each way makes its kept message once.
  ASSERT_TRUE(waitFor([&] {
    const auto s = producer.stats();
    return s.heartbeats_sent >= 2 && s.heartbeats_received >= 2;
  }));

  constexpr std::uint64_t kCount = 400;
  std::uint64_t delivered = 0;
  std::uint64_t in_order = 0;
  tt::testing::AllocationScope scope;
  for (std::uint64_t seq = kWarmUp + 1; seq <= kWarmUp + kCount; ++seq) {
    if (producer.publish(observation(seq)) != tt::link::PublishResult::kQueued) break;
    // One message in flight at a time: each goes through both I/O threads
    // while the scope counts; 1 ms apart so pings and heartbeats interleave.
    if (!consumer.mailbox().waitPop(d, 2 * tt::kNanosPerSecond)) break;
    ++delivered;
    in_order += d.observation.sequence == seq ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::uint64_t allocations = scope.count();
  EXPECT_EQ(allocations, 0U) << "over " << delivered << " messages";
  EXPECT_EQ(delivered, kCount);
  EXPECT_EQ(in_order, kCount);
  // The periodic messages ran inside the region too.
  EXPECT_GT(producer.stats().pings_answered, pings_before);
  EXPECT_GT(producer.stats().heartbeats_received, heartbeats_before);
  producer.stop();
  consumer.stop();
}

}  // namespace
