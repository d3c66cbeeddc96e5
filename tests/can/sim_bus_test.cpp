#include "tt/can/sim_bus.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace tt::can {
namespace {

TEST(SimBus, FrameReachesEveryOtherEndpointButNotTheSender) {
  SimBus bus;
  auto a = bus.connect("a");
  auto b = bus.connect("b");
  auto c = bus.connect("c");
  const Frame sent = Frame::make(0x123, {1, 2, 3});
  ASSERT_FALSE(a->send(sent));
  Frame got;
  ASSERT_FALSE(b->receive(got, 0));
  EXPECT_EQ(got, sent);
  EXPECT_GT(got.timestamp, 0);
  ASSERT_FALSE(c->receive(got, 0));
  EXPECT_EQ(got, sent);
  EXPECT_EQ(a->receive(got, 0), BusErrc::timeout);
  EXPECT_EQ(bus.framesCarried(), 1U);
}

TEST(SimBus, KeepsOrderAndStampsWithTheGivenClock) {
  ManualClock clock(1000);
  SimBus bus(SimBus::Options{16, &clock});
  auto a = bus.connect();
  auto b = bus.connect();
  for (std::uint8_t i = 0; i < 5; ++i) {
    clock.advance(10);
    ASSERT_FALSE(a->send(Frame::make(0x100 + i, {i})));
  }
  for (std::uint8_t i = 0; i < 5; ++i) {
    Frame f;
    ASSERT_FALSE(b->receive(f, 0));
    EXPECT_EQ(f.id, 0x100U + i);
    EXPECT_EQ(f.timestamp, 1010 + 10 * i);
  }
}

TEST(SimBus, RejectsInvalidFrames) {
  SimBus bus;
  auto a = bus.connect();
  Frame f = Frame::make(0x800, {});  // 12 bits in a standard id
  EXPECT_EQ(a->send(f), BusErrc::invalid_frame);
  f.id = 0x7FF;
  f.dlc = 9;
  EXPECT_EQ(a->send(f), BusErrc::invalid_frame);
  EXPECT_EQ(a->stats().send_errors, 2U);
}

TEST(SimBus, FullQueueDropsAndCounts) {
  SimBus bus(SimBus::Options{4, nullptr});
  auto a = bus.connect();
  auto b = bus.connect();
  for (int i = 0; i < 6; ++i) ASSERT_FALSE(a->send(Frame::make(0x10, {})));
  EXPECT_EQ(b->pending(), 4U);
  EXPECT_EQ(b->stats().rx_dropped, 2U);
}

TEST(SimBus, BlockingReceiveWakesOnFrameFromAnotherThread) {
  SimBus bus;
  auto a = bus.connect();
  auto b = bus.connect();
  std::thread sender([&] { a->send(Frame::make(0x42, {9})); });
  Frame f;
  EXPECT_FALSE(b->receive(f, -1));
  EXPECT_EQ(f.id, 0x42U);
  sender.join();
}

TEST(SimBus, CloseWakesBlockedReceivers) {
  SimBus bus;
  auto a = bus.connect();
  std::thread closer([&] { bus.close(); });
  Frame f;
  EXPECT_EQ(a->receive(f, -1), BusErrc::closed);
  closer.join();
  EXPECT_EQ(a->send(Frame::make(1, {})), BusErrc::closed);
}

TEST(SimBus, SynchronousHandlerMayAnswerInsideTheDelivery) {
  SimBus bus;
  auto master = bus.connect("master");
  auto echo = bus.connect("echo");
  SimBusEndpoint* echo_ptr = echo.get();
  echo->setHandler([echo_ptr](const Frame& f) {
    Frame reply = f;
    reply.id = f.id + 1;
    echo_ptr->send(reply);
  });
  std::vector<Frame> tapped;
  bus.setTap([&](const Frame& f) { tapped.push_back(f); });
  ASSERT_FALSE(master->send(Frame::make(0x600, {7})));
  Frame f;
  ASSERT_FALSE(master->receive(f, 0));
  EXPECT_EQ(f.id, 0x601U);
  ASSERT_EQ(tapped.size(), 2U);
  EXPECT_EQ(tapped[0].id, 0x600U);
  EXPECT_EQ(tapped[1].id, 0x601U);
}

TEST(SimBus, EndpointOutlivingTheBusReportsClosed) {
  std::unique_ptr<SimBusEndpoint> a;
  {
    SimBus bus;
    a = bus.connect();
  }
  Frame f;
  EXPECT_EQ(a->receive(f, 0), BusErrc::closed);
}

TEST(BusErrc, MessagesNameTheProblem) {
  std::error_code ec = BusErrc::tx_buffer_full;
  EXPECT_EQ(std::string(ec.category().name()), "tt.can");
  EXPECT_NE(ec.message().find("ENOBUFS"), std::string::npos);
}

}  // namespace
}  // namespace tt::can
