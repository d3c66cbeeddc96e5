// Each validation rule, one test per rule, plus the protocol phase rules.
#include "tt/wire/validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tt/v1/link.pb.h"

namespace {

using tt::wire::Observation;
using tt::wire::ValidationLimits;
using tt::wire::Verdict;

constexpr tt::Nanos kNow = 50 * tt::kNanosPerSecond;

Observation good() {
  Observation o;
  o.sequence = 10;
  o.capture_time = kNow - 5 * tt::kNanosPerMilli;
  o.position_m = {0.5, -0.1, 0.3};
  o.num_centres = 2;
  o.centres[0] = {0, 600.0, 400.0};
  o.centres[1] = {1, 700.0, 410.0};
  o.position_sigma_m = 0.003;
  o.reprojection_error_px = 0.5;
  return o;
}

Verdict check(const Observation& o, const Observation* last = nullptr) {
  return tt::wire::checkObservation(o, last, kNow, ValidationLimits{});
}

TEST(Validation, GoodObservationIsAccepted) {
  EXPECT_EQ(check(good()), Verdict::kAccept);
}

TEST(Validation, NanAndInfAnywhereAreRejected) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double v : bad) {
    for (int k = 0; k < 3; ++k) {
      auto o = good();
      o.position_m[static_cast<std::size_t>(k)] = v;
      EXPECT_EQ(check(o), Verdict::kNonFinite) << k;
    }
    auto o = good();
    o.centres[1].v_px = v;
    EXPECT_EQ(check(o), Verdict::kNonFinite);
    o = good();
    o.position_sigma_m = v;
    EXPECT_EQ(check(o), Verdict::kNonFinite);
    o = good();
    o.reprojection_error_px = v;
    EXPECT_EQ(check(o), Verdict::kNonFinite);
  }
}

TEST(Validation, PositionOutsideTheWorldBoxIsRejected) {
  const ValidationLimits limits;
  for (std::size_t k = 0; k < 3; ++k) {
    auto o = good();
    o.position_m[k] = limits.position_max_m[k] + 1e-9;
    EXPECT_EQ(check(o), Verdict::kOutOfRange) << k;
    o.position_m[k] = limits.position_min_m[k] - 1e-9;
    EXPECT_EQ(check(o), Verdict::kOutOfRange) << k;
    o.position_m[k] = limits.position_max_m[k];  // the bound itself is inside
    EXPECT_EQ(check(o), Verdict::kAccept) << k;
  }
}

TEST(Validation, BadCentresAndSigmaAreRejected) {
  auto o = good();
  o.centres[0].u_px = 1e6;
  EXPECT_EQ(check(o), Verdict::kOutOfRange);
  o = good();
  o.position_sigma_m = -0.1;
  EXPECT_EQ(check(o), Verdict::kOutOfRange);
  o = good();
  o.reprojection_error_px = -1.0;
  EXPECT_EQ(check(o), Verdict::kOutOfRange);
  o = good();
  o.num_centres = tt::wire::kMaxCameras + 1;
  EXPECT_EQ(check(o), Verdict::kTooManyCentres);
}

TEST(Validation, CaptureTimeFromTheFutureIsRejected) {
  const ValidationLimits limits;
  auto o = good();
  o.capture_time = kNow + limits.max_future;
  EXPECT_EQ(check(o), Verdict::kAccept);
  o.capture_time = kNow + limits.max_future + 1;
  EXPECT_EQ(check(o), Verdict::kFromFuture);
  o.capture_time = std::numeric_limits<tt::Nanos>::max();
  EXPECT_EQ(check(o), Verdict::kFromFuture);
  o.capture_time = std::numeric_limits<tt::Nanos>::min();  // far past: no overflow
  EXPECT_EQ(check(o), Verdict::kAccept);
}

TEST(Validation, CaptureTimeOrSequenceGoingBackwardsIsRejected) {
  const auto last = good();
  auto o = good();
  o.sequence = last.sequence + 1;
  o.capture_time = last.capture_time - 1;
  EXPECT_EQ(check(o, &last), Verdict::kBackwards);
  o.capture_time = last.capture_time + 1;
  o.sequence = last.sequence;  // a repeated sequence is a duplicate
  EXPECT_EQ(check(o, &last), Verdict::kBackwards);
  o.sequence = last.sequence + 1;
  EXPECT_EQ(check(o, &last), Verdict::kAccept);
}

TEST(Validation, DataBeforeHelloClosesTheConnection) {
  tt::wire::ConsumerProtocol protocol;
  tt::v1::Envelope obs;
  obs.mutable_observation()->set_sequence(1);
  EXPECT_EQ(protocol.onMessage(obs), Verdict::kBeforeHello);
  tt::v1::Envelope ping;
  ping.mutable_ping()->set_id(1);
  EXPECT_EQ(protocol.onMessage(ping), Verdict::kBeforeHello);
  EXPECT_TRUE(tt::wire::closesConnection(Verdict::kBeforeHello));
  EXPECT_FALSE(tt::wire::closesConnection(Verdict::kFromFuture));
}

TEST(Validation, HelloThenDataIsAcceptedAndASecondHelloIsNot) {
  tt::wire::ConsumerProtocol protocol;
  tt::v1::Envelope hello;
  hello.mutable_hello()->set_node_name("vision");
  EXPECT_EQ(protocol.onMessage(hello), Verdict::kAccept);
  EXPECT_EQ(protocol.phase(), tt::wire::ConsumerProtocol::Phase::kHelloReceived);
  tt::v1::Envelope obs;
  obs.mutable_observation()->set_sequence(1);
  EXPECT_EQ(protocol.onMessage(obs), Verdict::kAccept);
  EXPECT_EQ(protocol.onMessage(hello), Verdict::kUnexpected);
  EXPECT_EQ(protocol.onMessage(tt::v1::Envelope{}), Verdict::kEmptyEnvelope);
}

TEST(Validation, HelloVersionRoleAndName) {
  const auto v = static_cast<std::uint32_t>(tt::v1::SCHEMA_VERSION_CURRENT);
  using tt::wire::HelloCheck;
  EXPECT_EQ(tt::wire::checkHello(v, tt::v1::ROLE_PRODUCER, 6, tt::v1::ROLE_PRODUCER),
            HelloCheck::kOk);
  EXPECT_EQ(tt::wire::checkHello(v + 1, tt::v1::ROLE_PRODUCER, 6, tt::v1::ROLE_PRODUCER),
            HelloCheck::kVersionMismatch);
  EXPECT_EQ(tt::wire::checkHello(0, tt::v1::ROLE_PRODUCER, 6, tt::v1::ROLE_PRODUCER),
            HelloCheck::kVersionMismatch);
  EXPECT_EQ(tt::wire::checkHello(v, tt::v1::ROLE_CONSUMER, 6, tt::v1::ROLE_PRODUCER),
            HelloCheck::kWrongRole);
  EXPECT_EQ(tt::wire::checkHello(v, tt::v1::ROLE_PRODUCER, 0, tt::v1::ROLE_PRODUCER),
            HelloCheck::kBadName);
  EXPECT_EQ(tt::wire::checkHello(v, tt::v1::ROLE_PRODUCER, 65, tt::v1::ROLE_PRODUCER),
            HelloCheck::kBadName);
}

TEST(Validation, EveryVerdictHasAName) {
  for (std::size_t i = 0; i < tt::wire::kVerdictCount; ++i) {
    EXPECT_STRNE(tt::wire::toString(static_cast<Verdict>(i)), "?") << i;
  }
}

}  // namespace
