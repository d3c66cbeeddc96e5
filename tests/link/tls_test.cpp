// TLS on the link over loopback, with certificates made by
// scripts/make_lab_certs.sh: the stream arrives in order and complete; a
// producer whose certificate is not pinned (or from another CA) is refused
// by the consumer, a consumer that is not pinned by the producer; and the
// config errors (bad fingerprints, missing files) name file, key and value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "raw_peer.hpp"
#include "tls_certs.hpp"
#include "tt/link/consumer.hpp"
#include "tt/link/link_config.hpp"
#include "tt/link/producer.hpp"
#include "wait_for.hpp"

namespace {

using ::testing::HasSubstr;
using tt::Nanos;
using tt::link::Consumer;
using tt::link::ConsumerConfig;
using tt::link::Producer;
using tt::link::ProducerConfig;
using tt::testing::LabCerts;

using tt::testing::waitFor;

ConsumerConfig consumerConfig(const LabCerts& certs) {
  ConsumerConfig c;
  c.port = 0;
  c.mailbox_capacity = 100000;
  c.heartbeat_interval = 20 * tt::kNanosPerMilli;
  c.dead_peer_timeout = 300 * tt::kNanosPerMilli;
  c.clock_sync_interval = 5 * tt::kNanosPerMilli;
  c.handshake_timeout =
      150 * tt::kNanosPerMilli;  // below dead_peer_timeout: a silent peer is a handshake timeout
  c.log_interval = 0;
  c.tls = certs.tls("motion_node", "vision_node");
  return c;
}

ProducerConfig producerConfig(const LabCerts& certs, std::uint16_t port,
                              const std::string& node = "vision_node") {
  ProducerConfig p;
  p.port = port;
  p.node_name = node;
  p.heartbeat_interval = 20 * tt::kNanosPerMilli;
  p.dead_peer_timeout = 300 * tt::kNanosPerMilli;
  p.reconnect_initial = 10 * tt::kNanosPerMilli;
  p.reconnect_max = 80 * tt::kNanosPerMilli;
  p.tls = certs.tls(node, "motion_node");
  return p;
}

tt::wire::Observation observation(std::uint64_t seq) {
  tt::wire::Observation o;
  o.sequence = seq;
  o.capture_time = tt::monotonicNow();
  o.position_m = {0.1 * static_cast<double>(seq % 10), 0.2, 0.3};
  o.num_centres = 2;
  o.centres[0] = {0, 100.0 + static_cast<double>(seq % 1000), 200.0};
  o.centres[1] = {1, 110.0, 201.0};
  return o;
}

TEST(LinkTls, FingerprintsParseInBothFormsAndRejectMalformedOnes) {
  const std::string colons =
      "12:75:71:0A:BA:EE:E3:ED:B3:81:3D:AA:7F:DA:B3:33:75:EA:9E:D5:A1:EE:47:B0:48:97:1C:92:DB:01:"
      "D1:C1";
  const auto a = tt::link::parseFingerprint(colons);
  ASSERT_TRUE(a);
  EXPECT_EQ((*a)[0], 0x12);
  EXPECT_EQ((*a)[31], 0xC1);
  EXPECT_EQ(tt::link::toString(*a), colons);
  std::string bare;
  for (const char c : colons) {
    if (c != ':') bare.push_back(static_cast<char>(std::tolower(c)));
  }
  EXPECT_EQ(tt::link::parseFingerprint(bare), a);
  for (const std::string& bad :
       {std::string(""), colons.substr(3), colons + ":00", ":" + colons, colons + ":",
        "1:275" + colons.substr(5), colons.substr(0, 94) + "G1",
        std::string("12::75") + colons.substr(5)}) {
    EXPECT_FALSE(tt::link::parseFingerprint(bad)) << bad;
  }
}

TEST(LinkTls, CertificateFingerprintMatchesTheOpensslCommand) {
  LabCerts certs("fp");
  ASSERT_TRUE(certs.ok);
  const std::string out = certs.dir + "/fp.txt";
  ASSERT_EQ(std::system(("openssl x509 -noout -fingerprint -sha256 -in " +
                         certs.pem("vision_node") + " | sed 's/^.*=//' > " + out)
                            .c_str()),
            0);
  std::ifstream in(out);
  std::string expected;
  std::getline(in, expected);
  const auto fp = tt::link::certificateFingerprint(certs.pem("vision_node"));
  ASSERT_TRUE(fp);
  EXPECT_EQ(tt::link::toString(*fp), expected);
}

TEST(LinkTls, StreamArrivesCompleteAndInOrder) {
  LabCerts certs("stream");
  ASSERT_TRUE(certs.ok);
  tt::MonotonicClock clock;
  Consumer consumer(consumerConfig(certs), clock);
  consumer.start();
  Producer producer(producerConfig(certs, consumer.port()), clock);
  producer.start();
  ASSERT_TRUE(waitFor([&] { return producer.ready(); })) << producer.lastError();
  constexpr std::uint64_t kCount = 20000;  // several TLS records per socket write
  for (std::uint64_t s = 1; s <= kCount; ++s) {
    while (producer.publish(observation(s)) != tt::link::PublishResult::kQueued) {
      std::this_thread::yield();
    }
  }
  ASSERT_TRUE(waitFor([&] { return consumer.stats().delivered == kCount; }, 20.0))
      << consumer.stats().delivered;
  tt::link::DeliveredObservation d;
  for (std::uint64_t s = 1; s <= kCount; ++s) {
    ASSERT_TRUE(consumer.mailbox().tryPop(d));
    ASSERT_EQ(d.observation.sequence, s);
    ASSERT_DOUBLE_EQ(d.observation.centres[0].u_px, 100.0 + static_cast<double>(s % 1000));
    ASSERT_EQ(d.producerName(), "vision_node");
  }
  const auto s = consumer.stats();
  EXPECT_EQ(s.refused_tls, 0U);
  ASSERT_EQ(s.peers.size(), 1U);
  EXPECT_TRUE(s.peers[0].clock_valid);  // pings and pongs went through TLS too
  producer.stop();
  consumer.stop();
}

TEST(LinkTls, ConsumerRefusesAnUnpinnedOrForeignCertificate) {
  LabCerts certs("refuse", "rogue");
  LabCerts foreign("foreign");
  ASSERT_TRUE(certs.ok && foreign.ok);
  tt::MonotonicClock clock;
  Consumer consumer(consumerConfig(certs), clock);
  consumer.start();
  {
    // Signed by the lab CA, but not pinned by the consumer.
    Producer rogue(producerConfig(certs, consumer.port(), "rogue"), clock);
    rogue.start();
    ASSERT_TRUE(waitFor([&] { return consumer.stats().refused_tls >= 1; }));
    EXPECT_FALSE(rogue.ready());
    rogue.stop();
  }
  {
    // Another CA's vision_node (which pins our motion_node, so only the
    // consumer's chain check can refuse it).
    auto config = producerConfig(foreign, consumer.port());
    config.tls.ca_file = certs.dir + "/ca.pem";
    config.tls.peer_fingerprints = certs.tls("vision_node", "motion_node").peer_fingerprints;
    Producer stranger(config, clock);
    stranger.start();
    ASSERT_TRUE(waitFor([&] { return consumer.stats().refused_tls >= 2; }));
    EXPECT_FALSE(stranger.ready());
    stranger.stop();
  }
  {
    // Plaintext to the TLS port: a valid hello gets no answer but the close.
    tt::testing::RawPeer plain;
    ASSERT_TRUE(plain.connect("127.0.0.1", consumer.port()));
    ASSERT_TRUE(plain.sendHello(tt::v1::SCHEMA_VERSION_CURRENT, tt::v1::ROLE_PRODUCER, "x"));
    EXPECT_TRUE(plain.waitClosed());
    EXPECT_TRUE(waitFor([&] { return consumer.stats().refused_tls >= 3; }));
  }
  EXPECT_EQ(consumer.stats().delivered, 0U);
  // The genuine producer still gets in.
  Producer genuine(producerConfig(certs, consumer.port()), clock);
  genuine.start();
  EXPECT_TRUE(waitFor([&] { return genuine.ready(); })) << genuine.lastError();
  genuine.stop();
  consumer.stop();
}

TEST(LinkTls, ProducerRefusesAConsumerItDoesNotPin) {
  LabCerts certs("pin", "impostor");
  ASSERT_TRUE(certs.ok);
  tt::MonotonicClock clock;
  auto cc = consumerConfig(certs);
  cc.tls = certs.tls("impostor", "vision_node");  // a lab certificate, not motion_node's
  Consumer consumer(cc, clock);
  consumer.start();
  Producer producer(producerConfig(certs, consumer.port()), clock);
  producer.start();
  ASSERT_TRUE(waitFor([&] { return producer.stats().tls_failures >= 1; }));
  EXPECT_THAT(producer.lastError(), HasSubstr("not pinned in link.producer.tls.peer_fingerprints"));
  EXPECT_FALSE(producer.ready());
  producer.stop();
  consumer.stop();
}

TEST(LinkTls, SilentClientIsClosedAfterTheHandshakeTimeout) {
  LabCerts certs("silent");
  ASSERT_TRUE(certs.ok);
  tt::MonotonicClock clock;
  Consumer consumer(consumerConfig(certs), clock);
  consumer.start();
  tt::testing::RawPeer silent;  // connects, says nothing
  ASSERT_TRUE(silent.connect("127.0.0.1", consumer.port()));
  EXPECT_TRUE(silent.waitClosed(5000));
  EXPECT_EQ(consumer.stats().refused_timeout, 1U);
  consumer.stop();
}

// The defaults with TLS on, from a string (relative paths then stay as given).
std::string tlsVariant(const std::string& from, const std::string& to) {
  std::ifstream in(std::string(TT_CONFIG_DIR) + "/link.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto pos = text.find(a);
    EXPECT_NE(pos, std::string::npos) << a;
    if (pos != std::string::npos) text.replace(pos, a.size(), b);
  };
  replace("enabled: false", "enabled: true");
  const std::string fp =
      "\"12:75:71:0A:BA:EE:E3:ED:B3:81:3D:AA:7F:DA:B3:33:75:EA:9E:D5:A1:EE:47:B0:48:97:1C:92:DB:01:"
      "D1:C1\"";
  replace("peer_fingerprints: []", "peer_fingerprints: [" + fp + "]");
  replace("peer_fingerprints: []", "peer_fingerprints: [" + fp + "]");
  if (!from.empty()) replace(from, to);
  return text;
}

std::string configError(const std::string& yaml) {
  try {
    tt::link::loadLinkConfig(tt::config::Reader::fromString(yaml, "tls-link.yaml"));
  } catch (const tt::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(LinkTls, ConfigErrorsNameFileKeyAndValue) {
  EXPECT_EQ(configError(tlsVariant("", "")), "");
  auto e = configError(tlsVariant("peer_fingerprints: [\"12:75", "peer_fingerprints: [\"12:7G"));
  EXPECT_THAT(e, HasSubstr("tls-link.yaml"));
  EXPECT_THAT(e, HasSubstr("link.consumer.tls.peer_fingerprints"));
  EXPECT_THAT(e, HasSubstr("12:7G"));
  // Pinned nothing with TLS on.
  const auto empty_pins = configError(tlsVariant(
      "      # SHA-256 fingerprint of the motion node's certificate.\n      peer_fingerprints: [\"",
      "      peer_fingerprints: []\n      # [\""));
  EXPECT_THAT(empty_pins, HasSubstr("link.producer.tls.peer_fingerprints"));
  EXPECT_THAT(empty_pins, HasSubstr("is empty"));
  // A missing certificate file: the link end refuses to start, naming the
  // key, the path and where it was set.
  const auto config =
      tt::link::loadLinkConfig(tt::config::Reader::fromString(tlsVariant("", ""), "tls-link.yaml"));
  tt::MonotonicClock clock;
  try {
    Producer producer(config.producer, clock);
    ADD_FAILURE() << "a producer without its certificate file started";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_THAT(what, HasSubstr("ca_file 'tls/ca.pem'"));
    EXPECT_THAT(what, HasSubstr("tls-link.yaml: link.tls.ca_file"));
  }
  LabCerts certs("config");
  ASSERT_TRUE(certs.ok);
  auto cc = config.consumer;
  cc.port = 0;
  cc.tls.ca_file = certs.dir + "/ca.pem";
  cc.tls.cert_file = certs.dir + "/nowhere.pem";
  Consumer consumer(cc, clock);
  try {
    consumer.start();
    ADD_FAILURE() << "a consumer without its certificate file started";
  } catch (const std::runtime_error& error) {
    EXPECT_THAT(std::string(error.what()), HasSubstr("cert_file '" + cc.tls.cert_file + "'"));
  }
  // A key that is not the certificate's.
  cc.tls.cert_file = certs.pem("motion_node");
  cc.tls.key_file = certs.key("vision_node");
  Consumer mismatched(cc, clock);
  try {
    mismatched.start();
    ADD_FAILURE() << "a consumer with another node's key started";
  } catch (const std::runtime_error& error) {
    EXPECT_THAT(std::string(error.what()), HasSubstr("does not belong to the certificate"));
  }
}

TEST(LinkTls, FileRelativePathsResolveNextToTheConfigFile) {
  LabCerts certs("paths");
  ASSERT_TRUE(certs.ok);
  const std::string path = certs.dir + "/link.yaml";
  std::ofstream(path) << tlsVariant("ca_file: tls/ca.pem", "ca_file: ca.pem");
  const auto config = tt::link::loadLinkConfig(path);
  EXPECT_EQ(config.consumer.tls.ca_file, certs.dir + "/ca.pem");
  EXPECT_EQ(config.producer.tls.cert_file, certs.dir + "/tls/vision_node.pem");
}

}  // namespace
