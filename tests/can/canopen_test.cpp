// PDO packing, CiA 402 statusword decoding and transitions, units, bus load,
// EMCY, heartbeat and COB-ID classification.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "tt/canopen/bus_load.hpp"
#include "tt/canopen/cia402.hpp"
#include "tt/canopen/emcy.hpp"
#include "tt/canopen/heartbeat.hpp"
#include "tt/canopen/nmt.hpp"
#include "tt/canopen/pdo.hpp"
#include "tt/canopen/units.hpp"

namespace tt::canopen {
namespace {

using cia402::PowerState;

TEST(Pdo, RpdoBytesAreControlwordThenTargetLittleEndian) {
  const can::Frame f = encodeRpdo(3, {0x000F, -2});
  EXPECT_EQ(f.id, 0x203U);
  EXPECT_EQ(f.dlc, 6);
  const std::array<std::uint8_t, 6> want{0x0F, 0x00, 0xFE, 0xFF, 0xFF, 0xFF};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
}

TEST(Pdo, TpdoRoundTripAndLengthCheck) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<std::int32_t> pos(INT32_MIN, INT32_MAX);
  for (int i = 0; i < 1000; ++i) {
    const CspFeedback fb{static_cast<std::uint16_t>(rng()), pos(rng)};
    const auto back = decodeTpdo(encodeTpdo(7, fb));
    ASSERT_TRUE(back);
    EXPECT_EQ(back->statusword, fb.statusword);
    EXPECT_EQ(back->actual_position, fb.actual_position);
  }
  can::Frame bad = encodeTpdo(1, {0x27, 5});
  bad.dlc = 5;
  EXPECT_FALSE(decodeTpdo(bad));
  const auto cmd = decodeRpdo(encodeRpdo(2, {0x1F, 123456}));
  ASSERT_TRUE(cmd);
  EXPECT_EQ(cmd->target_position, 123456);
}

TEST(Pdo, MappingEntriesAsCiA301Writes) {
  EXPECT_EQ(kCspRpdoMapping[0].mappingValue(), 0x60400010U);
  EXPECT_EQ(kCspRpdoMapping[1].mappingValue(), 0x607A0020U);
  EXPECT_EQ(kCspTpdoMapping[0].mappingValue(), 0x60410010U);
  EXPECT_EQ(kCspTpdoMapping[1].mappingValue(), 0x60640020U);
}

// Every one of the 65536 statuswords: the decoding must match CiA 402 table 30 written out bit by
// bit.
TEST(Cia402, EveryStatuswordDecodesPerTable) {
  for (std::uint32_t sw = 0; sw <= 0xFFFF; ++sw) {
    const bool b0 = sw & 1, b1 = sw & 2, b2 = sw & 4, b3 = sw & 8, b5 = sw & 32, b6 = sw & 64;
    std::optional<PowerState> want;
    if (!b0 && !b1 && !b2 && !b3 && !b6)
      want = PowerState::not_ready_to_switch_on;
    else if (!b0 && !b1 && !b2 && !b3 && b6)
      want = PowerState::switch_on_disabled;
    else if (b0 && !b1 && !b2 && !b3 && b5 && !b6)
      want = PowerState::ready_to_switch_on;
    else if (b0 && b1 && !b2 && !b3 && b5 && !b6)
      want = PowerState::switched_on;
    else if (b0 && b1 && b2 && !b3 && b5 && !b6)
      want = PowerState::operation_enabled;
    else if (b0 && b1 && b2 && !b3 && !b5 && !b6)
      want = PowerState::quick_stop_active;
    else if (b0 && b1 && b2 && b3 && !b6)
      want = PowerState::fault_reaction_active;
    else if (!b0 && !b1 && !b2 && b3 && !b6)
      want = PowerState::fault;
    const auto s = static_cast<std::uint16_t>(sw);
    EXPECT_EQ(cia402::isDefinedStatusword(s), want.has_value()) << std::hex << sw;
    // Undefined patterns must never look healthy.
    EXPECT_EQ(cia402::decodeStatusword(s), want.value_or(PowerState::fault)) << std::hex << sw;
  }
}

TEST(Cia402, TypicalStatuswords) {
  EXPECT_EQ(cia402::decodeStatusword(0x0250), PowerState::switch_on_disabled);
  EXPECT_EQ(cia402::decodeStatusword(0x0231), PowerState::ready_to_switch_on);
  EXPECT_EQ(cia402::decodeStatusword(0x0233), PowerState::switched_on);
  EXPECT_EQ(cia402::decodeStatusword(0x1637), PowerState::operation_enabled);
  EXPECT_EQ(cia402::decodeStatusword(0x0217), PowerState::quick_stop_active);
  EXPECT_EQ(cia402::decodeStatusword(0x021F), PowerState::fault_reaction_active);
  EXPECT_EQ(cia402::decodeStatusword(0x0218), PowerState::fault);
}

// A model drive that follows CiA 402 figure 23 for the commands, to check
// that stepping reaches operation enabled from every state.
PowerState applyControlword(PowerState s, std::uint16_t cw, std::uint16_t prev) {
  const std::uint16_t c = cw & 0x8F;
  const bool reset_edge = (cw & 0x80) && !(prev & 0x80);
  switch (s) {
    case PowerState::switch_on_disabled:
      return (c & 0x87) == 0x06 ? PowerState::ready_to_switch_on : s;
    case PowerState::ready_to_switch_on:
      if ((c & 0x8F) == 0x07 || (c & 0x8F) == 0x0F) return PowerState::switched_on;
      return (c & 0x02) ? s : PowerState::switch_on_disabled;
    case PowerState::switched_on:
      if ((c & 0x8F) == 0x0F) return PowerState::operation_enabled;
      return (c & 0x02) ? s : PowerState::switch_on_disabled;
    case PowerState::operation_enabled:
      if ((c & 0x86) == 0x02) return PowerState::quick_stop_active;
      return (c & 0x02) ? s : PowerState::switch_on_disabled;
    case PowerState::quick_stop_active:
      return (c & 0x02) ? s : PowerState::switch_on_disabled;
    case PowerState::fault:
      return reset_edge ? PowerState::switch_on_disabled : s;
    case PowerState::not_ready_to_switch_on:
      return PowerState::switch_on_disabled;
    case PowerState::fault_reaction_active:
      return PowerState::fault;
  }
  return s;
}

TEST(Cia402, SteppingReachesOperationEnabledFromEveryState) {
  for (int start = 0; start <= static_cast<int>(PowerState::fault); ++start) {
    PowerState s = static_cast<PowerState>(start);
    std::uint16_t prev = 0;
    int steps = 0;
    while (s != PowerState::operation_enabled && steps < 10) {
      const std::uint16_t cw = cia402::stepTowardEnabled(s, prev, true);
      s = applyControlword(s, cw, prev);
      prev = cw;
      ++steps;
    }
    EXPECT_EQ(s, PowerState::operation_enabled) << cia402::toString(static_cast<PowerState>(start));
    EXPECT_LE(steps, 6);
  }
}

TEST(Cia402, FaultIsHeldWithoutPermissionAndResetNeedsAnEdge) {
  EXPECT_EQ(cia402::stepTowardEnabled(PowerState::fault, 0, false), 0x0000);
  EXPECT_EQ(cia402::stepTowardEnabled(PowerState::fault, 0, true), 0x0080);
  EXPECT_EQ(cia402::stepTowardEnabled(PowerState::fault, 0x0080, true), 0x0000);
  EXPECT_EQ(cia402::stepTowardEnabled(PowerState::switch_on_disabled, 0, true), 0x0006);
  EXPECT_EQ(cia402::stepTowardEnabled(PowerState::ready_to_switch_on, 6, true), 0x0007);
  EXPECT_EQ(cia402::stepTowardEnabled(PowerState::switched_on, 7, true), 0x000F);
}

TEST(Units, CountsAndRadiansAgreeWithTheClosedForm) {
  const JointScale s{
      .gear_ratio = 100, .counts_per_motor_rev = 4096, .direction = -1, .zero_offset_counts = 1000};
  // One joint turn = 100 motor turns = 409600 counts.
  EXPECT_EQ(s.toCounts(2 * std::numbers::pi), -409600 + 1000);
  EXPECT_EQ(s.toCounts(0), 1000);
  EXPECT_NEAR(s.toRadians(s.toCounts(0.7)), 0.7, s.resolution());
  EXPECT_NEAR(s.resolution(), 2 * std::numbers::pi / 409600, 1e-15);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> q(-3.5, 3.5);
  for (int i = 0; i < 1000; ++i) {
    const double a = q(rng);
    EXPECT_LE(std::abs(s.toRadians(s.toCounts(a)) - a), 0.5 * s.resolution() + 1e-12);
  }
}

TEST(Units, SaturatesInsteadOfWrapping) {
  const JointScale s{.gear_ratio = 160, .counts_per_motor_rev = 1 << 20};
  EXPECT_EQ(s.toCounts(1e9), INT32_MAX);
  EXPECT_EQ(s.toCounts(-1e9), INT32_MIN);
  EXPECT_EQ(s.toCounts(std::nan("")), INT32_MIN);
}

TEST(BusLoad, FrameBitsMatchTheWorstCaseStuffingFormula) {
  // Davis et al. 2007: 8n + 47 + floor((34 + 8n - 1) / 4) for 11-bit ids.
  for (std::uint8_t n = 0; n <= 8; ++n)
    EXPECT_EQ(frameBitsWorstCase(n), 8U * n + 47U + (34U + 8U * n - 1U) / 4U);
  EXPECT_EQ(frameBitsWorstCase(0), 55U);
  EXPECT_EQ(frameBitsWorstCase(8), 135U);
  EXPECT_EQ(frameBitsWorstCase(8, true), 160U);
}

TEST(BusLoad, SevenCspDrivesAt3ms) {
  const BusLoad b = computeBusLoad({});
  // SYNC 55 + 14 frames of 6 bytes at 115 bits = 1665 bits per cycle.
  EXPECT_EQ(b.bits_per_cycle, 55U + 14U * 115U);
  EXPECT_NEAR(b.heartbeat_bits_per_cycle, 7 * 65 * 0.03, 1e-9);
  EXPECT_NEAR(b.load, (1665 + 7 * 65 * 0.03) / 3000.0, 1e-12);
  CyclicLayout slow = {};
  slow.bitrate = 500e3;
  EXPECT_GT(computeBusLoad(slow).load, 1.0);  // 7 drives do not fit at 500 kbit/s
}

TEST(Emcy, DecodesCodeAndRegister) {
  const auto e = parseEmcy(can::Frame::make(0x083, {0x10, 0x23, 0x03, 1, 2, 3, 4, 5}));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->error_code, 0x2310);
  EXPECT_EQ(e->error_register, 0x03);
  EXPECT_FALSE(e->isReset());
  EXPECT_EQ(describeErrorRegister(0x03), "generic, current");
  EXPECT_EQ(describeErrorRegister(0xB8),
            "temperature, communication, device profile specific, "
            "manufacturer specific");
  EXPECT_EQ(describeErrorRegister(0), "no error");
  EXPECT_EQ(describeEmcy(*e),
            "EMCY 0x2310 (continuous over-current), error register 0x03 (generic, current)");
  EXPECT_EQ(errorCodeText(0x8611), "following error");
  EXPECT_EQ(errorCodeText(0x4210), "temperature");
  EXPECT_FALSE(parseEmcy(can::Frame::make(0x083, {1, 2})));
}

TEST(Heartbeat, TimesOutTheSilentNodeAndKeepsState) {
  HeartbeatConsumer hb;
  hb.expect(1, fromMillis(30), 0);
  hb.expect(2, fromMillis(30), 0);
  can::Frame f = can::Frame::make(0x701, {0x05});
  f.timestamp = fromMillis(20);
  EXPECT_EQ(hb.onFrame(f), NmtState::operational);
  EXPECT_FALSE(hb.firstTimedOut(fromMillis(25)));
  EXPECT_EQ(hb.firstTimedOut(fromMillis(31)), 2);
  EXPECT_FALSE(hb.onFrame(can::Frame::make(0x181, {0x05})));
  EXPECT_FALSE(hb.onFrame(can::Frame::make(0x701, {0x33})));  // not an NMT state
  EXPECT_EQ(hb.state(1), NmtState::operational);
  EXPECT_TRUE(hb.seen(1));
  EXPECT_FALSE(hb.seen(2));
}

TEST(Cob, ClassifiesThePredefinedConnectionSet) {
  EXPECT_EQ(classify(can::Frame::make(0x000, {1, 0})).service, Service::nmt);
  EXPECT_EQ(classify(syncFrame()).service, Service::sync);
  const Classified e = classify(can::Frame::make(0x087, {}));
  EXPECT_EQ(e.service, Service::emcy);
  EXPECT_EQ(e.node, 7);
  EXPECT_EQ(classify(can::Frame::make(0x183, {})).service, Service::tpdo1);
  EXPECT_EQ(classify(can::Frame::make(0x5FF, {})).service, Service::sdo_response);
  EXPECT_EQ(classify(can::Frame::make(0x700, {})).service, Service::other);
  EXPECT_EQ(nmtFrame(NmtCommand::reset_node, 0), can::Frame::make(0, {0x81, 0}));
}

}  // namespace
}  // namespace tt::canopen
