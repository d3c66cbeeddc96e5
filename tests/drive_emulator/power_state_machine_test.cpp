// Every transition of the CiA 402 power state machine (CiA 402-2 figure 16)
// and the statusword pattern of every state.
#include "tt/drive_sim/power_state_machine.hpp"

#include <gtest/gtest.h>

#include <ostream>
#include <string>

namespace tt::drive_sim {
namespace {

constexpr std::uint16_t kShutdown = 0x06;
constexpr std::uint16_t kSwitchOn = 0x07;
constexpr std::uint16_t kEnable = 0x0F;
constexpr std::uint16_t kDisableVoltage = 0x00;
constexpr std::uint16_t kQuickStop = 0x02;
constexpr std::uint16_t kFaultReset = 0x80;

PowerStateMachine at(PowerState target, std::int16_t quick_stop_option = 2) {
  PowerStateMachine m;
  m.setQuickStopOption(quick_stop_option);
  m.reset();
  m.initialised();
  switch (target) {
    case PowerState::not_ready_to_switch_on:
      m.reset();
      break;
    case PowerState::switch_on_disabled:
      break;
    case PowerState::ready_to_switch_on:
      m.applyControlword(kShutdown);
      break;
    case PowerState::switched_on:
      m.applyControlword(kShutdown);
      m.applyControlword(kSwitchOn);
      break;
    case PowerState::operation_enabled:
      m.applyControlword(kShutdown);
      m.applyControlword(kSwitchOn);
      m.applyControlword(kEnable);
      break;
    case PowerState::quick_stop_active:
      m.applyControlword(kShutdown);
      m.applyControlword(kSwitchOn);
      m.applyControlword(kEnable);
      m.applyControlword(kQuickStop);
      break;
    case PowerState::fault_reaction_active:
      m.raiseFault();
      break;
    case PowerState::fault:
      m.raiseFault();
      m.faultReactionComplete();
      break;
  }
  EXPECT_EQ(m.state(), target);
  return m;
}

struct Case {
  PowerState from;
  std::uint16_t controlword;
  PowerState to;
  int transition;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << toString(c.from) << " + controlword " << c.controlword << " -> " << toString(c.to);
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  return "transition" + std::to_string(info.param.transition) + "_" + std::to_string(info.index);
}

class Transitions : public ::testing::TestWithParam<Case> {};

TEST_P(Transitions, ControlwordMovesTheMachine) {
  const Case c = GetParam();
  PowerStateMachine m = at(c.from);
  m.applyControlword(c.controlword);
  EXPECT_EQ(m.state(), c.to) << toString(c.from) << " + 0x" << std::hex << c.controlword;
  EXPECT_EQ(m.lastTransition(), c.transition);
}

using enum PowerState;
INSTANTIATE_TEST_SUITE_P(
    Cia402, Transitions,
    ::testing::Values(Case{switch_on_disabled, kShutdown, ready_to_switch_on, 2},
                      Case{ready_to_switch_on, kSwitchOn, switched_on, 3},
                      Case{switched_on, kEnable, operation_enabled, 4},
                      Case{ready_to_switch_on, kEnable, operation_enabled, 4},  // 3 + 4
                      Case{operation_enabled, kSwitchOn, switched_on, 5},
                      Case{switched_on, kShutdown, ready_to_switch_on, 6},
                      Case{ready_to_switch_on, kQuickStop, switch_on_disabled, 7},
                      Case{ready_to_switch_on, kDisableVoltage, switch_on_disabled, 7},
                      Case{operation_enabled, kShutdown, ready_to_switch_on, 8},
                      Case{operation_enabled, kDisableVoltage, switch_on_disabled, 9},
                      Case{switched_on, kDisableVoltage, switch_on_disabled, 10},
                      Case{switched_on, kQuickStop, switch_on_disabled, 10},
                      Case{operation_enabled, kQuickStop, quick_stop_active, 11},
                      Case{quick_stop_active, kDisableVoltage, switch_on_disabled, 12},
                      Case{fault, kFaultReset, switch_on_disabled, 15}),
    caseName);

TEST(PowerStateMachine, CommandsWithoutEffectLeaveTheState) {
  for (std::uint16_t cw : {kSwitchOn, kEnable, kQuickStop, kDisableVoltage}) {
    PowerStateMachine m = at(switch_on_disabled);
    EXPECT_FALSE(m.applyControlword(cw));
    EXPECT_EQ(m.state(), switch_on_disabled);
  }
  PowerStateMachine f = at(fault);
  for (std::uint16_t cw : {kShutdown, kSwitchOn, kEnable}) {
    f.applyControlword(cw);
    EXPECT_EQ(f.state(), fault);
  }
  PowerStateMachine q = at(quick_stop_active);  // option 2: enable does not return
  q.applyControlword(kEnable);
  EXPECT_EQ(q.state(), quick_stop_active);
}

TEST(PowerStateMachine, PowerOnAndInitialisation) {
  PowerStateMachine m;
  m.reset();
  EXPECT_EQ(m.state(), not_ready_to_switch_on);
  EXPECT_EQ(m.lastTransition(), 0);
  m.applyControlword(kShutdown);  // no effect before initialisation
  EXPECT_EQ(m.state(), not_ready_to_switch_on);
  m.initialised();
  EXPECT_EQ(m.state(), switch_on_disabled);
  EXPECT_EQ(m.lastTransition(), 1);
}

TEST(PowerStateMachine, FaultFromEveryStateAndReactionComplete) {
  for (PowerState s : {switch_on_disabled, ready_to_switch_on, switched_on, operation_enabled,
                       quick_stop_active}) {
    PowerStateMachine m = at(s);
    m.raiseFault();
    EXPECT_EQ(m.state(), fault_reaction_active);
    EXPECT_EQ(m.lastTransition(), 13);
    m.applyControlword(kFaultReset);  // ignored while the reaction runs
    EXPECT_EQ(m.state(), fault_reaction_active);
    m.faultReactionComplete();
    EXPECT_EQ(m.state(), fault);
    EXPECT_EQ(m.lastTransition(), 14);
  }
}

TEST(PowerStateMachine, FaultResetNeedsARisingEdge) {
  PowerStateMachine m = at(switch_on_disabled);
  m.applyControlword(kFaultReset);  // bit 7 already high when the fault comes
  m.raiseFault();
  m.faultReactionComplete();
  m.applyControlword(kFaultReset);
  EXPECT_EQ(m.state(), fault);
  m.applyControlword(0x00);
  m.applyControlword(kFaultReset);
  EXPECT_EQ(m.state(), switch_on_disabled);
}

TEST(PowerStateMachine, QuickStopOptions) {
  // 2: ramp, then switch on disabled (transition 12 automatic).
  PowerStateMachine two = at(quick_stop_active, 2);
  two.quickStopComplete();
  EXPECT_EQ(two.state(), switch_on_disabled);
  EXPECT_EQ(two.lastTransition(), 12);
  // 6: ramp and stay; enable operation returns (transition 16).
  PowerStateMachine six = at(quick_stop_active, 6);
  six.quickStopComplete();
  EXPECT_EQ(six.state(), quick_stop_active);
  six.applyControlword(kEnable);
  EXPECT_EQ(six.state(), operation_enabled);
  EXPECT_EQ(six.lastTransition(), 16);
  // 0: the drive is disabled at once.
  PowerStateMachine zero = at(operation_enabled, 0);
  zero.applyControlword(kQuickStop);
  EXPECT_EQ(zero.state(), switch_on_disabled);
}

TEST(PowerStateMachine, StatuswordEncodesEveryState) {
  for (PowerState s : {not_ready_to_switch_on, switch_on_disabled, ready_to_switch_on, switched_on,
                       operation_enabled, quick_stop_active, fault_reaction_active, fault}) {
    const PowerStateMachine m = at(s);
    EXPECT_EQ(decodeStatusword(m.statusword()), s) << toString(s);
  }
  // The exact patterns of CiA 402 table 30 (bit 9 remote set, bit 4 voltage).
  EXPECT_EQ(at(switch_on_disabled).statusword() & 0x6F, 0x40);
  EXPECT_EQ(at(ready_to_switch_on).statusword() & 0x6F, 0x21);
  EXPECT_EQ(at(switched_on).statusword() & 0x6F, 0x23);
  EXPECT_EQ(at(operation_enabled).statusword() & 0x6F, 0x27);
  EXPECT_EQ(at(quick_stop_active).statusword() & 0x6F, 0x07);
  EXPECT_EQ(at(fault_reaction_active).statusword() & 0x4F, 0x0F);
  EXPECT_EQ(at(fault).statusword() & 0x4F, 0x08);
  EXPECT_TRUE(at(operation_enabled).powered());
  EXPECT_FALSE(at(switched_on).powered());
}

TEST(PowerStateMachine, DecodesStatuswordsWithExtraBits) {
  EXPECT_EQ(decodeStatusword(0x1237), operation_enabled);  // + bits 9, 12
  EXPECT_EQ(decodeStatusword(0x0250), switch_on_disabled);
  EXPECT_EQ(decodeStatusword(0x0218), fault);
}

}  // namespace
}  // namespace tt::drive_sim
