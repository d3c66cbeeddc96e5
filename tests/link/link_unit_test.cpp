// Pure tests of tt_link pieces: CIDR allowlist parsing, link.yaml loading and
// its errors, the latest-wins mailbox, track files and CSV tracks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tt/link/cidr.hpp"
#include "tt/link/link_config.hpp"
#include "tt/link/mailbox.hpp"
#include "tt/link/track_file.hpp"

namespace {

using ::testing::HasSubstr;
using tt::link::Cidr;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tt_link_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(Cidr, ParsesAndMatches) {
  const auto net = Cidr::parse("10.20.0.0/16");
  ASSERT_TRUE(net);
  EXPECT_TRUE(net->contains(*tt::link::parseIpv4("10.20.255.1")));
  EXPECT_FALSE(net->contains(*tt::link::parseIpv4("10.21.0.1")));
  EXPECT_EQ(net->toString(), "10.20.0.0/16");
  const auto host = Cidr::parse("192.168.1.7");
  ASSERT_TRUE(host);
  EXPECT_EQ(host->prefix_length, 32);
  EXPECT_TRUE(host->contains(*tt::link::parseIpv4("192.168.1.7")));
  EXPECT_FALSE(host->contains(*tt::link::parseIpv4("192.168.1.8")));
  const auto all = Cidr::parse("0.0.0.0/0");
  ASSERT_TRUE(all);
  EXPECT_TRUE(all->contains(*tt::link::parseIpv4("8.8.8.8")));
  // Host bits are masked off: 10.1.2.3/8 is the 10.0.0.0/8 network.
  EXPECT_EQ(Cidr::parse("10.1.2.3/8")->toString(), "10.0.0.0/8");
}

TEST(Cidr, RejectsMalformed) {
  for (const char* bad : {"", "10.0.0", "10.0.0.0/33", "10.0.0.0/", "256.0.0.1", "a.b.c.d",
                          "10.0.0.0/8x", "1.2.3.4.5", "10.0.0.0/-1", "1..2.3"}) {
    EXPECT_FALSE(Cidr::parse(bad)) << bad;
  }
}

TEST(LinkConfig, DefaultsFileLoads) {
  const auto c = tt::link::loadLinkConfig(std::string(TT_CONFIG_DIR) + "/link.yaml");
  EXPECT_EQ(c.consumer.listen_address, "127.0.0.1");
  EXPECT_EQ(c.consumer.port, 47800);
  EXPECT_EQ(c.producer.port, c.consumer.port);
  ASSERT_EQ(c.consumer.allowlist.size(), 1U);
  EXPECT_TRUE(c.consumer.allowlist[0].contains(*tt::link::parseIpv4("127.0.0.1")));
  EXPECT_EQ(c.consumer.dead_peer_timeout, tt::kNanosPerSecond);
  EXPECT_EQ(c.producer.heartbeat_interval, 100 * tt::kNanosPerMilli);
  EXPECT_DOUBLE_EQ(c.consumer.limits.position_max_m[2], 3.0);
}

// The defaults with one line replaced, loaded from a string.
std::string variant(const std::string& from, const std::string& to) {
  std::ifstream in(std::string(TT_CONFIG_DIR) + "/link.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string loadError(const std::string& yaml) {
  try {
    tt::link::loadLinkConfig(tt::config::Reader::fromString(yaml, "test-link.yaml"));
  } catch (const tt::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(LinkConfig, ErrorsNameFileKeyAndValue) {
  auto e = loadError(variant("port: 47800", "port: 70000"));
  EXPECT_THAT(e, HasSubstr("test-link.yaml"));
  EXPECT_THAT(e, HasSubstr("port"));
  EXPECT_THAT(e, HasSubstr("70000"));
  e = loadError(variant("[127.0.0.0/8]", "[127.0.0.0/8, 10.0.0/8]"));
  EXPECT_THAT(e, HasSubstr("allowlist"));
  EXPECT_THAT(e, HasSubstr("10.0.0/8"));
  e = loadError(variant("listen_address: 127.0.0.1", "listen_address: localhost"));
  EXPECT_THAT(e, HasSubstr("listen_address"));
  EXPECT_THAT(e, HasSubstr("localhost"));
  e = loadError(variant("dead_peer_timeout_s: 1.0", "dead_peer_timeout_s: 0.05"));
  EXPECT_THAT(e, HasSubstr("dead_peer_timeout_s"));
  e = loadError(variant("position_max_m: [3.0, 2.5, 3.0]", "position_max_m: [3.0, -2.6, 3.0]"));
  EXPECT_THAT(e, HasSubstr("position_max_m"));
  e = loadError(variant("reconnect_max_s: 2.0", "reconnect_max_s: 0.01"));
  EXPECT_THAT(e, HasSubstr("reconnect_max_s"));
  e = loadError(variant("max_frame_bytes: 65536", "max_frame_bytes: big"));
  EXPECT_THAT(e, HasSubstr("max_frame_bytes"));
  EXPECT_THAT(e, HasSubstr("big"));
}

TEST(LinkConfig, UnknownAndMissingKeysAreErrors) {
  auto e = loadError(variant("max_producers: 4", "max_producers: 4\n    max_produsers: 5"));
  EXPECT_THAT(e, HasSubstr("max_produsers"));
  e = loadError(variant("    mailbox_capacity: 256\n", ""));
  EXPECT_THAT(e, HasSubstr("mailbox_capacity"));
}

tt::link::DeliveredObservation item(std::uint64_t seq) {
  tt::link::DeliveredObservation d;
  d.observation.sequence = seq;
  return d;
}

TEST(Mailbox, LatestWinsWhenFull) {
  tt::link::ObservationMailbox box(4);
  for (std::uint64_t s = 1; s <= 10; ++s) box.push(item(s));
  EXPECT_EQ(box.size(), 4U);
  EXPECT_EQ(box.overwritten(), 6U);
  EXPECT_EQ(box.pushed(), 10U);
  std::vector<tt::link::DeliveredObservation> out(8);
  ASSERT_EQ(box.drain(out), 4U);
  for (std::uint64_t i = 0; i < 4; ++i) EXPECT_EQ(out[i].observation.sequence, 7 + i);
  tt::link::DeliveredObservation one;
  EXPECT_FALSE(box.tryPop(one));
  EXPECT_FALSE(box.waitPop(one, tt::kNanosPerMilli));
}

TEST(Mailbox, FifoBelowCapacityAndInterrupt) {
  tt::link::ObservationMailbox box(8);
  box.push(item(1));
  box.push(item(2));
  tt::link::DeliveredObservation one;
  ASSERT_TRUE(box.waitPop(one, tt::kNanosPerSecond));
  EXPECT_EQ(one.observation.sequence, 1U);
  ASSERT_TRUE(box.tryPop(one));
  EXPECT_EQ(one.observation.sequence, 2U);
  box.interrupt();
  EXPECT_FALSE(box.waitPop(one, 10 * tt::kNanosPerSecond));  // returns at once
}

TEST(TrackFile, RecordThenReadIsIdentical) {
  const auto path = tempPath("track.tt");
  std::vector<tt::link::DeliveredObservation> written;
  {
    tt::link::TrackRecorder rec(path, "unit test");
    for (std::uint64_t s = 1; s <= 50; ++s) {
      auto d = item(s);
      d.observation.capture_time = 1'000'000 * static_cast<tt::Nanos>(s);
      d.sender_capture_time = d.observation.capture_time + 5'000'000'000;
      d.receive_time = d.observation.capture_time + 30'000;
      d.observation.position_m = {0.01 * static_cast<double>(s), -0.5, 0.25};
      d.observation.num_centres = 2;
      d.observation.centres[0] = {0, 100.25, 200.5};
      d.observation.centres[1] = {1, 300.75, 400.125};
      d.observation.position_sigma_m = 0.001;
      std::snprintf(d.producer_name.data(), d.producer_name.size(), "vision");
      ASSERT_TRUE(rec.write(d));
      written.push_back(d);
    }
    rec.flush();
    EXPECT_EQ(rec.written(), 50U);
  }
  const auto track = tt::link::readAnyTrack(path);
  ASSERT_EQ(track.size(), written.size());
  for (std::size_t i = 0; i < track.size(); ++i) {
    auto expected = written[i].observation;
    expected.capture_time = written[i].sender_capture_time;  // files keep the sender clock
    EXPECT_EQ(track[i].observation, expected) << i;
    EXPECT_EQ(track[i].capture_time_motion, written[i].observation.capture_time);
    EXPECT_EQ(track[i].receive_time, written[i].receive_time);
    EXPECT_EQ(track[i].producer, "vision");
  }
  std::filesystem::remove(path);
}

TEST(TrackFile, TruncatedFileNamesTheOffset) {
  const auto path = tempPath("truncated.tt");
  {
    tt::link::TrackRecorder rec(path, "unit test");
    rec.write(item(1));
    rec.write(item(2));
  }
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 2);
  try {
    tt::link::readTrackFile(path);
    ADD_FAILURE() << "no error for a truncated file";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("truncated"));
  }
  std::filesystem::remove(path);
}

TEST(CsvTrack, ReadsHeaderCommentsAndRows) {
  const auto path = tempPath("track.csv");
  {
    std::ofstream out(path);
    out << "t,x,y,z\n# a "
           "comment\n0.000,-1.2,0.1,0.3\n0.008,-1.15,0.1,0.31\r\n0.016,-1.1,0.1,0.32\n";
  }
  const auto track = tt::link::readAnyTrack(path);
  ASSERT_EQ(track.size(), 3U);
  EXPECT_EQ(track[0].observation.sequence, 1U);
  EXPECT_EQ(track[2].observation.sequence, 3U);
  EXPECT_EQ(track[1].observation.capture_time, 8'000'000);
  EXPECT_DOUBLE_EQ(track[2].observation.position_m[0], -1.1);
  EXPECT_DOUBLE_EQ(track[2].observation.position_m[2], 0.32);
  std::filesystem::remove(path);
}

TEST(CsvTrack, BadLinesNameFileAndLine) {
  const auto path = tempPath("bad.csv");
  {
    std::ofstream out(path);
    out << "0.0,1,2,3\n0.1,1,two,3\n";
  }
  try {
    tt::link::readCsvTrack(path);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("line 2"));
  }
  {
    std::ofstream out(path);
    out << "0.2,1,2,3\n0.1,1,2,3\n";
  }
  EXPECT_THROW(tt::link::readCsvTrack(path), std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
