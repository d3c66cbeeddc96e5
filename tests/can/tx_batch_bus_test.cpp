// The batch API of Bus (its default implementation, here on SimBus) and
// TxBatchBus, the emulator's send-side batching.
#include "tt/can/tx_batch_bus.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "tt/can/sim_bus.hpp"

namespace tt::can {
namespace {

TEST(BusBatch, ReceiveBatchTakesEveryQueuedFrameUpToTheSpan) {
  SimBus bus;
  auto a = bus.connect();
  auto b = bus.connect();
  for (std::uint8_t i = 0; i < 5; ++i) ASSERT_FALSE(a->send(Frame::make(0x180 + i, {i})));
  std::array<Frame, 3> out;
  std::size_t count = 0;
  ASSERT_FALSE(b->receiveBatch(out, 0, count));
  ASSERT_EQ(count, 3U);
  for (std::uint8_t i = 0; i < 3; ++i) EXPECT_EQ(out[i], Frame::make(0x180 + i, {i}));
  ASSERT_FALSE(b->receiveBatch(out, 0, count));
  ASSERT_EQ(count, 2U);
  EXPECT_EQ(out[0], Frame::make(0x183, {3}));
  EXPECT_EQ(out[1], Frame::make(0x184, {4}));
  EXPECT_EQ(b->receiveBatch(out, 0, count), BusErrc::timeout);
  EXPECT_EQ(count, 0U);
  EXPECT_EQ(b->receiveBatch(out, 200 * kNanosPerMicro, count), BusErrc::timeout);
  EXPECT_EQ(count, 0U);
}

TEST(BusBatch, SendBatchKeepsOrderAndStopsAtTheFirstFailure) {
  SimBus bus;
  auto a = bus.connect();
  auto b = bus.connect();
  std::vector<Frame> frames{Frame::make(0x080, {}), Frame::make(0x201, {1}),
                            Frame::make(0x800, {}),  // 12-bit id: invalid
                            Frame::make(0x202, {2})};
  std::size_t sent = 99;
  EXPECT_EQ(a->sendBatch(frames, sent), BusErrc::invalid_frame);
  EXPECT_EQ(sent, 2U);
  Frame f;
  ASSERT_FALSE(b->receive(f, 0));
  EXPECT_EQ(f, frames[0]);
  ASSERT_FALSE(b->receive(f, 0));
  EXPECT_EQ(f, frames[1]);
  EXPECT_EQ(b->receive(f, 0), BusErrc::timeout);
}

TEST(TxBatchBus, HoldsFramesUntilFlushThenSendsThemInOrder) {
  SimBus bus;
  auto a = bus.connect();
  auto b = bus.connect();
  TxBatchBus tx(*a);
  for (std::uint8_t i = 1; i <= 7; ++i) ASSERT_FALSE(tx.send(Frame::make(0x180 + i, {i})));
  EXPECT_EQ(tx.queued(), 7U);
  Frame f;
  EXPECT_EQ(b->receive(f, 0), BusErrc::timeout);  // nothing on the bus yet
  ASSERT_FALSE(tx.flush());
  EXPECT_EQ(tx.queued(), 0U);
  for (std::uint8_t i = 1; i <= 7; ++i) {
    ASSERT_FALSE(b->receive(f, 0));
    EXPECT_EQ(f, Frame::make(0x180 + i, {i}));
  }
  EXPECT_EQ(b->receive(f, 0), BusErrc::timeout);
  EXPECT_FALSE(tx.flush());  // empty: nothing to do
  EXPECT_EQ(tx.dropped(), 0U);
}

TEST(TxBatchBus, RefusesInvalidFramesAtOnceAndFlushesWhenFull) {
  SimBus bus(SimBus::Options{4 * TxBatchBus::kCapacity, nullptr});
  auto a = bus.connect();
  auto b = bus.connect();
  TxBatchBus tx(*a);
  Frame bad = Frame::make(0x100, {});
  bad.dlc = 9;
  EXPECT_EQ(tx.send(bad), BusErrc::invalid_frame);
  EXPECT_EQ(tx.queued(), 0U);
  for (std::size_t i = 0; i <= TxBatchBus::kCapacity; ++i)
    ASSERT_FALSE(tx.send(Frame::make(0x300, {static_cast<std::uint8_t>(i)})));
  EXPECT_EQ(tx.queued(), 1U);  // the first kCapacity went out when the queue filled
  std::array<Frame, 2 * TxBatchBus::kCapacity> out;
  std::size_t count = 0;
  ASSERT_FALSE(b->receiveBatch(out, 0, count));
  ASSERT_EQ(count, TxBatchBus::kCapacity);
  for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(out[i].data[0], i);
  // Receiving passes through to the bus beneath.
  ASSERT_FALSE(b->send(Frame::make(0x080, {})));
  Frame f;
  ASSERT_FALSE(tx.receive(f, 0));
  EXPECT_EQ(f, Frame::make(0x080, {}));
}

}  // namespace
}  // namespace tt::can
