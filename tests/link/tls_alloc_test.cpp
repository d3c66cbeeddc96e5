// With TLS on, the link's per-message path still allocates nothing: publish()
// seals the record on the caller's thread, the consumer's I/O thread opens
// it, then decodes, validates and delivers. Heartbeats and clock-sync pings
// are kept out of the measured region (long intervals): their plaintext
// path is tests/link/link_alloc_test.cpp's; this test is about what TLS adds.
// tt_alloc_counter counts malloc (OpenSSL's CRYPTO_malloc ends there), calloc,
// realloc and new of every thread of the process.
#include <gtest/gtest.h>

#include <optional>
#include <thread>

#include "tls_certs.hpp"
#include "tt/link/consumer.hpp"
#include "tt/link/producer.hpp"
#include "tt/testing/alloc_counter.hpp"
#include "wait_for.hpp"

namespace {

using tt::Nanos;

using tt::testing::waitFor;

TEST(LinkTlsAllocation, EncryptedPublishAndDeliverAllocateNothingPerMessage) {
  tt::testing::LabCerts certs("alloc");
  ASSERT_TRUE(certs.ok);
  tt::MonotonicClock clock;
  tt::link::ConsumerConfig cc;
  cc.port = 0;
  cc.heartbeat_interval = 10 * tt::kNanosPerSecond;  // none inside the region
  cc.dead_peer_timeout = 30 * tt::kNanosPerSecond;
  cc.clock_sync_interval = 10 * tt::kNanosPerSecond;
  cc.log_interval = 0;
  cc.tls = certs.tls("motion_node", "vision_node");
  tt::link::Consumer consumer(cc, clock);
  consumer.start();
  tt::link::ProducerConfig pc;
  pc.port = consumer.port();
  pc.heartbeat_interval = 10 * tt::kNanosPerSecond;
  pc.dead_peer_timeout = 30 * tt::kNanosPerSecond;
  pc.tls = certs.tls("vision_node", "motion_node");
  tt::link::Producer producer(pc, clock);
  producer.start();
  ASSERT_TRUE(waitFor([&] { return producer.ready(); })) << producer.lastError();
  // Handshake, hello and the first pings are connection set-up, outside the region.
  ASSERT_TRUE(waitFor([&] {
    const auto s = consumer.stats();
    return !s.peers.empty() && s.peers[0].clock_valid;
  }));

  // A few messages before the region: the first use of OpenSSL's ciphers on
  // the publishing thread sets up that thread's OpenSSL state once.
  constexpr std::uint64_t kWarmUp = 5;
  constexpr std::uint64_t kCount = 400;
  std::uint64_t delivered = 0;
  std::uint64_t in_order = 0;
  tt::link::DeliveredObservation d;
  std::optional<tt::testing::AllocationScope> scope;
  for (std::uint64_t seq = 1; seq <= kWarmUp + kCount; ++seq) {
    if (seq == kWarmUp + 1) scope.emplace();
    tt::wire::Observation o;
    o.sequence = seq;
    o.capture_time = clock.now();
    o.position_m = {-1.0, 0.2, 0.3};
    o.num_centres = 2;
    o.centres[0] = {0, 512.0, 300.0};
    o.centres[1] = {1, 520.0, 301.0};
    if (producer.publish(o) != tt::link::PublishResult::kQueued) break;
    // One message in flight at a time, so each goes through both threads
    // while the scope counts.
    if (!consumer.mailbox().waitPop(d, 2 * tt::kNanosPerSecond)) break;
    ++delivered;
    in_order += d.observation.sequence == seq ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::uint64_t allocations = scope ? scope->count() : 1;
  EXPECT_EQ(allocations, 0U) << "over " << delivered - kWarmUp << " messages";
  EXPECT_EQ(delivered, kWarmUp + kCount);
  EXPECT_EQ(in_order, kWarmUp + kCount);
  EXPECT_EQ(consumer.stats().refused_tls, 0U);
  producer.stop();
  consumer.stop();
}

}  // namespace
