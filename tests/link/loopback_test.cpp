// The link over loopback: handshake, clock sync with an injected offset and
// jitter, ordered delivery, every refusal and validation path, dead peers and
// reconnection. Real sockets, real threads; bounded waits, no timing asserts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "raw_peer.hpp"
#include "tt/link/consumer.hpp"
#include "tt/link/producer.hpp"
#include "tt/v1/link.pb.h"
#include "tt/wire/clock_sync.hpp"
#include "wait_for.hpp"

namespace {

using ::testing::HasSubstr;
using tt::Nanos;
using tt::link::Consumer;
using tt::link::ConsumerConfig;
using tt::link::DeliveredObservation;
using tt::link::Producer;
using tt::link::ProducerConfig;
using P = tt::v1::Envelope::PayloadCase;

/// Another host's clock: offset from ours, and every reading jittered
/// uniformly by +-jitter (timestamping noise on that host).
class JitterClock final : public tt::Clock {
 public:
  JitterClock(Nanos offset, Nanos jitter, unsigned seed)
      : offset_(offset), jitter_(jitter), rng_(seed) {}
  [[nodiscard]] Nanos now() const noexcept override {
    std::lock_guard lock(mutex_);
    std::uniform_int_distribution<Nanos> d(-jitter_, jitter_);
    return tt::monotonicNow() + offset_ + d(rng_);
  }

 private:
  Nanos offset_;
  Nanos jitter_;
  mutable std::mutex mutex_;
  mutable std::mt19937_64 rng_;
};

using tt::testing::waitFor;

ConsumerConfig consumerConfig() {
  ConsumerConfig c;
  c.port = 0;  // ephemeral: tests run in parallel
  c.mailbox_capacity = 100000;
  c.heartbeat_interval = 20 * tt::kNanosPerMilli;
  c.dead_peer_timeout = 300 * tt::kNanosPerMilli;
  c.clock_sync_interval = 5 * tt::kNanosPerMilli;
  c.log_interval = 0;
  return c;
}

ProducerConfig producerConfig(std::uint16_t port, const std::string& name = "test_producer") {
  ProducerConfig p;
  p.port = port;
  p.node_name = name;
  p.heartbeat_interval = 20 * tt::kNanosPerMilli;
  p.dead_peer_timeout = 300 * tt::kNanosPerMilli;
  p.reconnect_initial = 10 * tt::kNanosPerMilli;
  p.reconnect_max = 80 * tt::kNanosPerMilli;
  return p;
}

tt::wire::Observation observation(std::uint64_t seq, Nanos capture) {
  tt::wire::Observation o;
  o.sequence = seq;
  o.capture_time = capture;
  o.position_m = {-1.0 + 0.001 * static_cast<double>(seq % 2000), 0.2, 0.3};
  o.num_centres = 2;
  o.centres[0] = {0, 512.0, 300.0};
  o.centres[1] = {1, 520.0, 301.0};
  return o;
}

/// Collects delivered observations from the callback (io thread).
struct Collector {
  std::mutex mutex;
  std::vector<DeliveredObservation> items;
  void attach(Consumer& c) {
    c.setObservationCallback([this](const DeliveredObservation& d) {
      std::lock_guard lock(mutex);
      items.push_back(d);
    });
  }
  std::size_t size() {
    std::lock_guard lock(mutex);
    return items.size();
  }
  std::vector<DeliveredObservation> copy() {
    std::lock_guard lock(mutex);
    return items;
  }
};

TEST(LinkLoopback, ClockOffsetOfSecondsWithJitterIsEstimatedWithin100us) {
  const Nanos offset = 5'300'000'000;  // the producer's clock runs 5.3 s ahead
  const Nanos jitter = 50'000;         // +-50 us on every producer timestamp
  tt::MonotonicClock motion_clock;
  JitterClock vision_clock(offset, jitter, 1234);
  Consumer consumer(consumerConfig(), motion_clock);
  Collector got;
  got.attach(consumer);
  consumer.start();
  Producer producer(producerConfig(consumer.port()), vision_clock);
  producer.start();
  ASSERT_TRUE(waitFor([&] { return producer.ready(); }));
  // Let the window fill with periodic pings.
  ASSERT_TRUE(waitFor([&] {
    const auto s = consumer.stats();
    return !s.peers.empty() &&
           s.peers[0].sync_samples >= 2 * tt::wire::ClockOffsetEstimator::kWindow;
  }));
  const auto stats = consumer.stats();
  ASSERT_EQ(stats.peers.size(), 1U);
  EXPECT_TRUE(stats.peers[0].clock_valid);
  EXPECT_NEAR(static_cast<double>(stats.peers[0].clock_offset), static_cast<double>(offset),
              100'000.0);
  // Capture times are converted: stamp with the exact (unjittered) offset clock.
  tt::OffsetClock exact(offset);
  std::vector<Nanos> true_times;
  for (std::uint64_t s = 1; s <= 50; ++s) {
    const Nanos t = exact.now();
    true_times.push_back(t - offset);
    ASSERT_EQ(producer.publish(observation(s, t)), tt::link::PublishResult::kQueued);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_TRUE(waitFor([&] { return got.size() == 50; }));
  const auto items = got.copy();
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(items[i].observation.capture_time,
              items[i].sender_capture_time - items[i].clock_offset);
    EXPECT_NEAR(static_cast<double>(items[i].observation.capture_time),
                static_cast<double>(true_times[i]), 100'000.0)
        << i;
    EXPECT_STREQ(items[i].producer_name.data(), "test_producer");
  }
  producer.stop();
  consumer.stop();
}

TEST(LinkLoopback, EveryObservationArrivesOnceInOrder) {
  tt::MonotonicClock clock;
  Consumer consumer(consumerConfig(), clock);
  Collector got;
  got.attach(consumer);
  consumer.start();
  Producer producer(producerConfig(consumer.port()), clock);
  producer.start();
  ASSERT_TRUE(waitFor([&] { return producer.ready(); }));
  constexpr std::uint64_t kCount = 20000;
  for (std::uint64_t s = 1; s <= kCount; ++s) {
    while (producer.publish(observation(s, clock.now())) != tt::link::PublishResult::kQueued) {
      std::this_thread::yield();  // buffer full: the link is the pace
    }
  }
  ASSERT_TRUE(waitFor([&] { return got.size() == kCount; })) << got.size();
  const auto items = got.copy();
  for (std::uint64_t i = 0; i < kCount; ++i) ASSERT_EQ(items[i].observation.sequence, i + 1);
  // The mailbox holds the same stream (capacity 100000: nothing overwritten).
  DeliveredObservation d;
  std::uint64_t expect = 1;
  while (consumer.mailbox().tryPop(d)) ASSERT_EQ(d.observation.sequence, expect++);
  EXPECT_EQ(expect, kCount + 1);
  const auto s = consumer.stats();
  EXPECT_EQ(s.delivered, kCount);
  EXPECT_EQ(s.mailbox_overwritten, 0U);
  EXPECT_EQ(producer.stats().published, kCount);
  producer.stop();
  consumer.stop();
}

TEST(LinkLoopback, PublishBeforeConnectionIsDroppedNotQueued) {
  tt::MonotonicClock clock;
  Producer producer(producerConfig(1), clock);  // nobody listens on port 1
  producer.start();
  EXPECT_EQ(producer.publish(observation(1, clock.now())), tt::link::PublishResult::kNotReady);
  EXPECT_TRUE(waitFor([&] { return producer.stats().connect_attempts >= 3; }));
  EXPECT_EQ(producer.stats().dropped_not_ready, 1U);
  EXPECT_THAT(producer.lastError(), HasSubstr("connect"));
  producer.stop();
}

TEST(LinkLoopback, WrongSchemaVersionIsRefusedWithAClearError) {
  tt::MonotonicClock clock;
  Consumer consumer(consumerConfig(), clock);
  consumer.start();
  tt::testing::RawPeer peer;
  ASSERT_TRUE(peer.connect("127.0.0.1", consumer.port()));
  ASSERT_TRUE(peer.sendHello(99, tt::v1::ROLE_PRODUCER, "future_vision"));
  const auto reply = peer.receiveKind(P::kError);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->error().code(), tt::v1::Error::CODE_VERSION_MISMATCH);
  EXPECT_THAT(reply->error().message(), HasSubstr("schema version mismatch"));
  EXPECT_THAT(reply->error().message(), HasSubstr("99"));
  EXPECT_TRUE(peer.waitClosed());
  EXPECT_TRUE(waitFor([&] { return consumer.stats().refused_hello == 1; }));
  consumer.stop();
}

TEST(LinkLoopback, WrongRoleIsRefused) {
  tt::MonotonicClock clock;
  Consumer consumer(consumerConfig(), clock);
  consumer.start();
  tt::testing::RawPeer peer;
  ASSERT_TRUE(peer.connect("127.0.0.1", consumer.port()));
  ASSERT_TRUE(peer.sendHello(tt::v1::SCHEMA_VERSION_CURRENT, tt::v1::ROLE_CONSUMER, "other"));
  const auto reply = peer.receiveKind(P::kError);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->error().code(), tt::v1::Error::CODE_WRONG_ROLE);
  EXPECT_TRUE(peer.waitClosed());
  consumer.stop();
}

TEST(LinkLoopback, ProducerRefusesAConsumerOfAnotherVersion) {
  tt::MonotonicClock clock;
  tt::testing::RawListener fake_consumer;
  Producer producer(producerConfig(fake_consumer.port()), clock);
  producer.start();
  auto peer = fake_consumer.accept();
  ASSERT_GE(peer.fd(), 0);
  ASSERT_TRUE(peer.receiveKind(P::kHello));
  ASSERT_TRUE(peer.sendHello(7, tt::v1::ROLE_CONSUMER, "old_motion"));
  const auto reply = peer.receiveKind(P::kError);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->error().code(), tt::v1::Error::CODE_VERSION_MISMATCH);
  EXPECT_TRUE(waitFor([&] { return producer.lastError().find("mismatch") != std::string::npos; }));
  EXPECT_FALSE(producer.ready());
  producer.stop();
}

TEST(LinkLoopback, ProducerShowsTheConsumersRefusal) {
  tt::MonotonicClock clock;
  auto config = consumerConfig();
  config.max_producers = 1;
  Consumer consumer(config, clock);
  consumer.start();
  Producer first(producerConfig(consumer.port(), "first"), clock);
  first.start();
  ASSERT_TRUE(waitFor([&] { return first.ready(); }));
  Producer second(producerConfig(consumer.port(), "second"), clock);
  second.start();
  ASSERT_TRUE(waitFor([&] { return second.stats().refusals >= 1; }));
  EXPECT_THAT(second.lastError(), HasSubstr("maximum of 1 producers"));
  EXPECT_FALSE(second.ready());
  EXPECT_TRUE(first.ready());
  EXPECT_GE(consumer.stats().refused_too_many, 1U);
  second.stop();
  first.stop();
  consumer.stop();
}

TEST(LinkLoopback, PeerOutsideTheAllowlistIsRefused) {
  tt::MonotonicClock clock;
  auto config = consumerConfig();
  config.allowlist = {*tt::link::Cidr::parse("10.0.0.0/8")};
  Consumer consumer(config, clock);
  consumer.start();
  tt::testing::RawPeer peer;
  ASSERT_TRUE(peer.connect("127.0.0.1", consumer.port()));
  const auto reply = peer.receiveKind(P::kError);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->error().code(), tt::v1::Error::CODE_NOT_ALLOWED);
  EXPECT_TRUE(peer.waitClosed());
  EXPECT_EQ(consumer.stats().refused_allowlist, 1U);
  EXPECT_EQ(consumer.stats().connections_accepted, 0U);
  consumer.stop();
}

// A misbehaving connection is closed; a well-behaved one next to it keeps going.
class Misbehaviour : public ::testing::Test {
 protected:
  void SetUp() override {
    consumer = std::make_unique<Consumer>(consumerConfig(), clock);
    got.attach(*consumer);
    consumer->start();
    good = std::make_unique<Producer>(producerConfig(consumer->port(), "good"), clock);
    good->start();
    ASSERT_TRUE(waitFor([&] { return good->ready(); }));
    ASSERT_TRUE(bad.connect("127.0.0.1", consumer->port()));
  }
  void TearDown() override {
    // The good producer still delivers after the bad one was dealt with.
    const auto before = got.size();
    ASSERT_EQ(good->publish(observation(next_seq++, clock.now())),
              tt::link::PublishResult::kQueued);
    EXPECT_TRUE(waitFor([&] { return got.size() == before + 1; }));
    EXPECT_TRUE(good->ready());
    good->stop();
    consumer->stop();
  }
  // Completes the handshake of the raw peer (answers pings until the hello).
  void handshake() {
    ASSERT_TRUE(bad.sendHello(tt::v1::SCHEMA_VERSION_CURRENT, tt::v1::ROLE_PRODUCER, "bad"));
    for (int i = 0; i < 100; ++i) {
      auto env = bad.receive();
      ASSERT_TRUE(env);
      if (env->payload_case() == P::kHello) return;
      if (env->payload_case() == P::kPing) {
        tt::v1::Envelope pong;
        pong.mutable_pong()->set_id(env->ping().id());
        pong.mutable_pong()->set_t1_ns(env->ping().t1_ns());
        pong.mutable_pong()->set_t2_ns(clock.now());
        pong.mutable_pong()->set_t3_ns(clock.now());
        ASSERT_TRUE(bad.send(pong));
      }
    }
    FAIL() << "no hello from the consumer";
  }
  bool sendObservation(const tt::wire::Observation& o) {
    tt::v1::Envelope env;
    tt::wire::toProto(o, *env.mutable_observation());
    return bad.send(env);
  }
  std::uint64_t verdictCount(tt::wire::Verdict v) {
    return consumer->stats().by_verdict[static_cast<std::size_t>(v)];
  }

  tt::MonotonicClock clock;
  std::unique_ptr<Consumer> consumer;
  std::unique_ptr<Producer> good;
  Collector got;
  tt::testing::RawPeer bad;
  std::uint64_t next_seq = 1;
};

TEST_F(Misbehaviour, DataBeforeHelloClosesTheConnection) {
  ASSERT_TRUE(sendObservation(observation(1, clock.now())));
  EXPECT_TRUE(bad.waitClosed());
  EXPECT_TRUE(waitFor([&] { return verdictCount(tt::wire::Verdict::kBeforeHello) == 1; }));
}

TEST_F(Misbehaviour, OversizeFrameClosesTheConnection) {
  std::uint8_t prefix[10];
  const auto n = tt::wire::writeVarint(10 * 1024 * 1024, prefix);
  ASSERT_TRUE(bad.sendBytes({prefix, n}));
  EXPECT_TRUE(bad.waitClosed());
  EXPECT_TRUE(waitFor([&] { return consumer->stats().framing_errors == 1; }));
}

TEST_F(Misbehaviour, UnparseablePayloadClosesTheConnection) {
  const std::uint8_t frame[] = {4, 0xFF, 0xFF, 0xFF, 0xFF};
  ASSERT_TRUE(bad.sendBytes(frame));
  EXPECT_TRUE(bad.waitClosed());
  EXPECT_TRUE(waitFor([&] { return verdictCount(tt::wire::Verdict::kUnparseable) == 1; }));
}

TEST_F(Misbehaviour, InvalidObservationsAreDroppedAndCountedConnectionKept) {
  handshake();
  const Nanos now = clock.now();
  auto nan = observation(1, now);
  nan.position_m[1] = std::numeric_limits<double>::quiet_NaN();
  auto far = observation(2, now);
  far.position_m[0] = 40.0;
  auto future = observation(3, now + 10 * tt::kNanosPerSecond);
  auto ok = observation(4, now);
  auto backwards = observation(5, now - tt::kNanosPerMilli);
  auto repeated = observation(4, now + 1);
  auto ok2 = observation(6, now + 2);
  for (const auto& o : {nan, far, future, ok, backwards, repeated, ok2}) {
    ASSERT_TRUE(sendObservation(o));
  }
  ASSERT_TRUE(waitFor([&] { return verdictCount(tt::wire::Verdict::kBackwards) == 2; }));
  EXPECT_EQ(verdictCount(tt::wire::Verdict::kNonFinite), 1U);
  EXPECT_EQ(verdictCount(tt::wire::Verdict::kOutOfRange), 1U);
  EXPECT_EQ(verdictCount(tt::wire::Verdict::kFromFuture), 1U);
  ASSERT_TRUE(waitFor([&] { return got.size() == 2; }));
  const auto items = got.copy();
  EXPECT_EQ(items[0].observation.sequence, 4U);
  EXPECT_EQ(items[1].observation.sequence, 6U);
  EXPECT_FALSE(bad.eof());
  EXPECT_EQ(consumer->stats().closed_protocol, 0U);
}

TEST_F(Misbehaviour, SilentPeerIsDeclaredDead) {
  handshake();
  EXPECT_TRUE(bad.waitClosed(3000));  // no heartbeats from us
  EXPECT_TRUE(waitFor([&] { return consumer->stats().dead_peers == 1; }));
}

TEST(LinkLoopback, ProducerDetectsASilentConsumerAndReconnects) {
  tt::MonotonicClock clock;
  tt::testing::RawListener silent;
  Producer producer(producerConfig(silent.port()), clock);
  producer.start();
  auto first = silent.accept();
  ASSERT_GE(first.fd(), 0);
  ASSERT_TRUE(waitFor([&] { return producer.stats().dead_peer_timeouts >= 1; }));
  auto second = silent.accept();  // the reconnection
  EXPECT_GE(second.fd(), 0);
  EXPECT_GE(producer.stats().connect_attempts, 2U);
  producer.stop();
}

TEST(LinkLoopback, ConsumerRestartProducerReconnectsAndResumes) {
  tt::MonotonicClock clock;
  auto config = consumerConfig();
  auto consumer = std::make_unique<Consumer>(config, clock);
  Collector got1;
  got1.attach(*consumer);
  consumer->start();
  const auto port = consumer->port();
  Producer producer(producerConfig(port), clock);
  producer.start();
  ASSERT_TRUE(waitFor([&] { return producer.ready(); }));
  std::uint64_t seq = 1;
  for (; seq <= 100; ++seq) producer.publish(observation(seq, clock.now()));
  ASSERT_TRUE(waitFor([&] { return got1.size() == 100; }));
  consumer->stop();
  consumer.reset();
  ASSERT_TRUE(waitFor([&] { return !producer.ready(); }));
  config.port = port;
  consumer = std::make_unique<Consumer>(config, clock);
  Collector got2;
  got2.attach(*consumer);
  consumer->start();
  ASSERT_TRUE(waitFor([&] { return producer.ready(); }));
  EXPECT_EQ(producer.stats().sessions, 2U);
  for (std::uint64_t i = 0; i < 100; ++i, ++seq) producer.publish(observation(seq, clock.now()));
  ASSERT_TRUE(waitFor([&] { return got2.size() == 100; }));
  const auto items = got2.copy();
  EXPECT_EQ(items.front().observation.sequence, 101U);
  EXPECT_EQ(items.back().observation.sequence, 200U);
  producer.stop();
  consumer->stop();
}

}  // namespace
