// The emulator's per-frame and per-step paths allocate nothing once built
// (the counting operator new of tt_alloc_counter replaces the global one in
// this binary).
#include <gtest/gtest.h>

#include "sim_rig.hpp"
#include "tt/testing/alloc_counter.hpp"

namespace tt::drive_sim {
namespace {

using testing::defaultDrives;
using testing::SimRig;

TEST(DriveEmulatorNoAllocation, CyclesSdoNmtAndFaultsAllocateNothing) {
  SimRig rig(defaultDrives(7));
  for (std::uint8_t n = 1; n <= 7; ++n) rig.configureCsp(n);
  rig.send(0x000, {0x01, 0x00});
  rig.drain();

  can::Frame sync = can::Frame::make(0x080, {});
  std::array<can::Frame, 7> rpdo{};
  for (std::uint8_t n = 1; n <= 7; ++n) {
    rpdo[n - 1].id = 0x200u + n;
    rpdo[n - 1].dlc = 6;
  }
  const can::Frame sdo_read = can::Frame::make(0x603, {0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0});
  const can::Frame sdo_segment = can::Frame::make(0x603, {0x60, 0, 0, 0, 0, 0, 0, 0});
  const can::Frame nmt_preop = can::Frame::make(0x000, {0x80, 0x05});
  const can::Frame nmt_start = can::Frame::make(0x000, {0x01, 0x05});

  tt::testing::AllocationScope scope;
  std::size_t received = 0;
  for (int c = 0; c < 300; ++c) {
    const std::uint16_t cw = c < 2 ? 0x06 : c < 4 ? 0x07 : 0x0F;
    rig.sendFrame(sync);
    for (auto& r : rpdo) {
      can::putU16(&r.data[0], cw);
      can::putU32(&r.data[2], static_cast<std::uint32_t>(c * 10));
      rig.sendFrame(r);
    }
    if (c == 100) rig.sendFrame(sdo_read);
    if (c == 101) rig.sendFrame(sdo_segment);
    if (c == 150) rig.emulator().find(2)->injectFault(kEmcyOverCurrent, rig.now());
    if (c == 200) rig.sendFrame(nmt_preop);
    if (c == 201) rig.sendFrame(nmt_start);
    rig.advance(3 * kNanosPerMilli);
    received += rig.drainCount();
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(received, 300u * 7u);
  EXPECT_EQ(rig.drive(2).powerState(), PowerState::fault);
}

}  // namespace
}  // namespace tt::drive_sim
