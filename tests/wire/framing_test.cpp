// Framing: varint length + payload, decoded incrementally from any split.
#include "tt/wire/framing.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tt/v1/link.pb.h"
#include "tt/wire/observation.hpp"

namespace {

using tt::wire::DecodeStatus;
using tt::wire::FrameDecoder;

tt::v1::Envelope observationEnvelope(std::uint64_t seq, std::size_t centres = 2) {
  tt::wire::Observation obs;
  obs.sequence = seq;
  obs.capture_time = 1'000'000'000LL + static_cast<long long>(seq) * 8'000'000LL;
  obs.position_m = {0.1 * static_cast<double>(seq), -0.2, 0.3};
  obs.num_centres = static_cast<std::uint32_t>(centres);
  for (std::size_t i = 0; i < centres; ++i) {
    obs.centres[i] = {static_cast<std::uint32_t>(i), 640.5 + static_cast<double>(i), 360.25};
  }
  obs.position_sigma_m = 0.002;
  obs.reprojection_error_px = 0.4;
  tt::v1::Envelope env;
  tt::wire::toProto(obs, *env.mutable_observation());
  return env;
}

// Frames of different sizes, including an empty Envelope and one whose length
// needs a two-byte varint.
std::vector<std::uint8_t> sampleStream(std::vector<std::string>& payloads) {
  std::vector<std::uint8_t> stream;
  std::vector<tt::v1::Envelope> messages;
  messages.push_back(observationEnvelope(1));
  messages.emplace_back();  // empty envelope: zero-length frame
  auto hello = tt::v1::Envelope();
  hello.mutable_hello()->set_node_name(std::string(300, 'n'));  // length >= 128
  messages.push_back(hello);
  messages.push_back(observationEnvelope(2, 0));
  messages.push_back(observationEnvelope(3, 4));
  for (const auto& m : messages) {
    payloads.push_back(m.SerializeAsString());
    EXPECT_TRUE(tt::wire::appendFrame(m, stream));
  }
  return stream;
}

std::vector<std::string> decodeAll(FrameDecoder& decoder, std::span<const std::uint8_t> input,
                                   DecodeStatus& last) {
  std::vector<std::string> out;
  std::span<const std::uint8_t> payload;
  while (true) {
    last = decoder.next(input, payload);
    if (last != DecodeStatus::kFrame) break;
    out.emplace_back(payload.begin(), payload.end());
  }
  return out;
}

TEST(Varint, MatchesProtobufEncoding) {
  for (std::uint64_t v : {0ULL, 1ULL, 127ULL, 128ULL, 300ULL, 16383ULL, 16384ULL, 65536ULL,
                          (1ULL << 32) - 1, ~0ULL}) {
    std::uint8_t mine[10];
    const std::size_t n = tt::wire::writeVarint(v, mine);
    // An independent encoder: protobuf's own uint64 field minus its tag byte.
    tt::v1::BallObservation msg;
    msg.set_sequence(v);
    const std::string ref = msg.SerializeAsString();
    if (v == 0) {
      EXPECT_EQ(n, 1U);
      EXPECT_EQ(mine[0], 0);
      continue;
    }
    ASSERT_EQ(ref.size(), n + 1) << v;
    EXPECT_EQ(std::string(reinterpret_cast<char*>(mine), n), ref.substr(1)) << v;
  }
}

TEST(FrameDecoder, WholeStreamAtOnce) {
  std::vector<std::string> expected;
  const auto stream = sampleStream(expected);
  FrameDecoder decoder;
  DecodeStatus last{};
  EXPECT_EQ(decodeAll(decoder, stream, last), expected);
  EXPECT_EQ(last, DecodeStatus::kNeedMore);
  EXPECT_EQ(decoder.pendingBytes(), 0U);
}

TEST(FrameDecoder, SplitAtEveryByteBoundary) {
  std::vector<std::string> expected;
  const auto stream = sampleStream(expected);
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    FrameDecoder decoder;
    DecodeStatus last{};
    auto got = decodeAll(decoder, std::span(stream).first(cut), last);
    ASSERT_EQ(last, DecodeStatus::kNeedMore) << cut;
    auto rest = decodeAll(decoder, std::span(stream).subspan(cut), last);
    ASSERT_EQ(last, DecodeStatus::kNeedMore) << cut;
    got.insert(got.end(), rest.begin(), rest.end());
    ASSERT_EQ(got, expected) << "split at byte " << cut;
  }
}

TEST(FrameDecoder, OneByteAtATimeAndRandomChunks) {
  std::vector<std::string> expected;
  const auto stream = sampleStream(expected);
  {
    FrameDecoder decoder;
    std::vector<std::string> got;
    DecodeStatus last{};
    for (std::size_t i = 0; i < stream.size(); ++i) {
      auto part = decodeAll(decoder, std::span(stream).subspan(i, 1), last);
      got.insert(got.end(), part.begin(), part.end());
    }
    EXPECT_EQ(got, expected);
  }
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    FrameDecoder decoder;
    std::vector<std::string> got;
    DecodeStatus last{};
    std::size_t pos = 0;
    while (pos < stream.size()) {
      const std::size_t n = std::min<std::size_t>(rng() % 40, stream.size() - pos);
      auto part = decodeAll(decoder, std::span(stream).subspan(pos, n), last);
      got.insert(got.end(), part.begin(), part.end());
      pos += n;
    }
    ASSERT_EQ(got, expected) << "trial " << trial;
  }
}

TEST(FrameDecoder, OversizeLengthIsStickyError) {
  FrameDecoder decoder(100);
  std::uint8_t stream[8];
  const std::size_t n = tt::wire::writeVarint(101, stream);
  std::span<const std::uint8_t> input(stream, n);
  std::span<const std::uint8_t> payload;
  EXPECT_EQ(decoder.next(input, payload), DecodeStatus::kOversize);
  std::span<const std::uint8_t> more(stream, 1);
  EXPECT_EQ(decoder.next(more, payload), DecodeStatus::kOversize);  // sticky
  decoder.reset();
  const std::size_t m = tt::wire::writeVarint(100, stream);  // exactly the limit is fine
  std::vector<std::uint8_t> frame(stream, stream + m);
  frame.resize(m + 100, 0x08);
  std::span<const std::uint8_t> ok(frame);
  EXPECT_EQ(decoder.next(ok, payload), DecodeStatus::kFrame);
  EXPECT_EQ(payload.size(), 100U);
}

TEST(FrameDecoder, OverlongVarintIsRejected) {
  FrameDecoder decoder;
  const std::uint8_t stream[] = {0x80, 0x80, 0x80, 0x80, 0x80, 0x01};
  std::span<const std::uint8_t> input(stream);
  std::span<const std::uint8_t> payload;
  EXPECT_EQ(decoder.next(input, payload), DecodeStatus::kBadLengthPrefix);
}

TEST(FrameDecoder, EncodeRefusesOversizeAndSmallBuffers) {
  auto env = observationEnvelope(7);
  const std::size_t size = env.ByteSizeLong();
  std::vector<std::uint8_t> out(size + 10);
  EXPECT_EQ(tt::wire::encodeFrame(env, out.data(), out.size(), size - 1), 0U);
  EXPECT_EQ(tt::wire::encodeFrame(env, out.data(), size, size), 0U);  // no room for the prefix
  EXPECT_EQ(tt::wire::encodeFrame(env, out.data(), out.size(), size), size + 1);
}

TEST(FrameDecoder, GarbageNeverCrashesAndFramesStayBounded) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<std::uint8_t> garbage(rng() % 2000);
    for (auto& b : garbage) b = static_cast<std::uint8_t>(rng());
    FrameDecoder decoder(512);
    std::span<const std::uint8_t> input(garbage);
    std::span<const std::uint8_t> payload;
    while (true) {
      const auto status = decoder.next(input, payload);
      if (status != DecodeStatus::kFrame) {
        if (status == DecodeStatus::kNeedMore) {
          EXPECT_TRUE(input.empty());
        }
        break;
      }
      EXPECT_LE(payload.size(), 512U);
      tt::v1::Envelope env;
      (void)env.ParseFromArray(payload.data(), static_cast<int>(payload.size()));
    }
  }
}

TEST(Observation, ProtoRoundTripIsExact) {
  const auto env = observationEnvelope(9, 3);
  tt::wire::Observation obs;
  ASSERT_TRUE(tt::wire::fromProto(env.observation(), obs));
  tt::v1::BallObservation again;
  tt::wire::toProto(obs, again);
  EXPECT_EQ(again.SerializeAsString(), env.observation().SerializeAsString());
  tt::v1::BallObservation many = env.observation();
  for (int i = 0; i < 3; ++i) many.add_centres();
  EXPECT_FALSE(tt::wire::fromProto(many, obs));  // 6 centres > kMaxCameras
  EXPECT_EQ(obs.num_centres, tt::wire::kMaxCameras);
}

}  // namespace
