// SocketCAN needs a kernel with CAN (the host has none; the vcan integration
// test runs under user-mode Linux). Here: failures are reported, not crashes.
#include "tt/can/socketcan_bus.hpp"

#include <gtest/gtest.h>

#include <array>

namespace tt::can {
namespace {

TEST(SocketCanBus, UnknownInterfaceIsAnErrorNotACrash) {
  SocketCanBus bus;
  const std::error_code ec = bus.open({.interface = "nosuchcan7"});
  EXPECT_TRUE(ec);
  EXPECT_FALSE(bus.isOpen());
  // Either the kernel has no CAN (EAFNOSUPPORT) or the interface is missing.
  EXPECT_TRUE(ec == BusErrc::interface_not_found ||
              ec == std::error_code(EAFNOSUPPORT, std::system_category()))
      << ec.message();
}

TEST(SocketCanBus, RejectsOverlongInterfaceName) {
  SocketCanBus bus;
  EXPECT_EQ(bus.open({.interface = "an_interface_name_longer_than_ifnamsiz"}),
            BusErrc::interface_not_found);
  EXPECT_EQ(bus.open({.interface = ""}), BusErrc::interface_not_found);
}

TEST(SocketCanBus, ClosedBusRefusesIo) {
  SocketCanBus bus;
  Frame f;
  EXPECT_EQ(bus.send(Frame::make(0x80, {})), BusErrc::closed);
  EXPECT_EQ(bus.receive(f, 0), BusErrc::closed);
  std::array<Frame, 4> frames{};
  std::size_t n = 9;
  EXPECT_EQ(bus.sendBatch(frames, n), BusErrc::closed);
  EXPECT_EQ(n, 0U);
  EXPECT_EQ(bus.receiveBatch(frames, 0, n), BusErrc::closed);
  EXPECT_EQ(bus.receiveBlocking(frames, n), BusErrc::closed);
  EXPECT_EQ(n, 0U);
  EXPECT_EQ(bus.receiveBufferBytes(), 0);
}

}  // namespace
}  // namespace tt::can
