// The per-message wire path allocates nothing in steady state: encoding an
// observation into a kept Envelope and frame buffer (producer), and decoding,
// parsing, validating and converting it (consumer).
#include <gtest/gtest.h>

#include <vector>

#include "tt/testing/alloc_counter.hpp"
#include "tt/v1/link.pb.h"
#include "tt/wire/clock_sync.hpp"
#include "tt/wire/envelope_parser.hpp"
#include "tt/wire/framing.hpp"
#include "tt/wire/observation.hpp"
#include "tt/wire/validation.hpp"

namespace {

tt::wire::Observation observation(std::uint64_t seq) {
  tt::wire::Observation o;
  o.sequence = seq;
  o.capture_time = 1'000'000 * static_cast<tt::Nanos>(seq);
  o.position_m = {0.1, 0.2, 0.3};
  o.num_centres = 2;
  o.centres[0] = {0, 600.0, 400.0};
  o.centres[1] = {1, 610.0, 401.0};
  return o;
}

TEST(WireAllocations, EncodeAndDecodePathAllocateNothing) {
  tt::v1::Envelope out_env;
  tt::wire::EnvelopeParser parser;
  std::vector<std::uint8_t> frame(1024);
  tt::wire::FrameDecoder decoder;
  const tt::wire::ValidationLimits limits;
  tt::wire::Observation last{};
  bool have_last = false;
  std::uint64_t accepted = 0;
  auto roundTrip = [&](std::uint64_t seq) {
    tt::wire::toProto(observation(seq), *out_env.mutable_observation());
    const std::size_t n = tt::wire::encodeFrame(out_env, frame.data(), frame.size());
    // Split in two so the decoder's own buffer is used too.
    std::span<const std::uint8_t> a(frame.data(), n / 2);
    std::span<const std::uint8_t> b(frame.data() + n / 2, n - n / 2);
    std::span<const std::uint8_t> payload;
    if (decoder.next(a, payload) != tt::wire::DecodeStatus::kNeedMore) return;
    if (decoder.next(b, payload) != tt::wire::DecodeStatus::kFrame) return;
    if (!parser.parse(payload) || parser.kind() != tt::v1::Envelope::kObservation) return;
    tt::wire::Observation obs;
    if (!tt::wire::fromProto(parser.observation(), obs)) return;
    if (tt::wire::checkObservation(obs, have_last ? &last : nullptr, 1'000'000'000'000LL, limits) !=
        tt::wire::Verdict::kAccept) {
      return;
    }
    tt::Nanos local = 0;
    if (!tt::wire::toLocalTime(obs.capture_time, 12345, local)) return;
    last = obs;
    have_last = true;
    ++accepted;
  };
  roundTrip(1);  // warm-up: the kept messages allocate their parts once
  tt::testing::AllocationScope scope;
  for (std::uint64_t s = 2; s <= 1000; ++s) roundTrip(s);
  EXPECT_EQ(scope.count(), 0U);
  EXPECT_EQ(accepted, 1000U);
}

}  // namespace

namespace {

// The fast path must agree with a plain Envelope parse on every frame.
TEST(EnvelopeParser, AgreesWithFullParse) {
  std::vector<tt::v1::Envelope> cases(6);
  tt::wire::toProto(observation(5), *cases[0].mutable_observation());
  cases[1].mutable_ping()->set_id(3);
  cases[2].mutable_hello()->set_node_name("x");
  // cases[3]: empty envelope
  tt::wire::toProto(observation(6), *cases[4].mutable_observation());
  cases[4].mutable_observation()->mutable_centres()->Clear();
  cases[5].mutable_heartbeat()->set_sent_ns(1);
  tt::wire::EnvelopeParser parser;
  for (const auto& c : cases) {
    const std::string bytes = c.SerializeAsString();
    std::span<const std::uint8_t> payload(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                          bytes.size());
    ASSERT_TRUE(parser.parse(payload));
    EXPECT_EQ(parser.kind(), c.payload_case());
    if (c.has_observation()) {
      EXPECT_EQ(parser.observation().SerializeAsString(), c.observation().SerializeAsString());
    }
  }
  // An observation field followed by another member: the last one wins, as in protobuf.
  std::string two = cases[0].SerializeAsString() + cases[1].SerializeAsString();
  ASSERT_TRUE(parser.parse({reinterpret_cast<const std::uint8_t*>(two.data()), two.size()}));
  EXPECT_EQ(parser.kind(), tt::v1::Envelope::kPing);
  // A truncated observation is unparseable on either path.
  std::string cut = cases[0].SerializeAsString();
  cut.resize(cut.size() - 3);
  EXPECT_FALSE(parser.parse({reinterpret_cast<const std::uint8_t*>(cut.data()), cut.size()}));
}

}  // namespace
