// The SDO client against CiA 301 byte sequences: a scripted server answers
// each expected request with the bytes the standard prescribes.
#include "tt/canopen/sdo_client.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "tt/can/sim_bus.hpp"
#include "tt/canopen/cob.hpp"
#include "tt/canopen/drive_setup.hpp"

namespace tt::canopen {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Exchange {
  Bytes request;   // what the client must send to 0x600+id
  Bytes response;  // what the server answers on 0x580+id; empty = silence
};

class ScriptedServer {
 public:
  ScriptedServer(can::SimBus& bus, std::uint8_t node) : node_(node), ep_(bus.connect("server")) {
    ep_->setHandler([this](const can::Frame& f) { onFrame(f); });
  }
  void expect(Bytes request, Bytes response) {
    script_.push_back({std::move(request), std::move(response)});
  }
  [[nodiscard]] bool done() const { return script_.empty(); }
  std::vector<Bytes> unexpected;  // requests that did not match the script
  std::vector<Bytes> seen;        // every request received

 private:
  void onFrame(const can::Frame& f) {
    if (f.id != cob::sdoRx(node_)) return;
    Bytes got(f.data.begin(), f.data.begin() + f.dlc);
    seen.push_back(got);
    if (script_.empty() || script_.front().request != got) {
      unexpected.push_back(got);
      return;
    }
    Bytes resp = script_.front().response;
    script_.pop_front();
    if (resp.empty()) return;
    can::Frame r;
    r.id = cob::sdoTx(node_);
    r.dlc = static_cast<std::uint8_t>(resp.size());
    std::copy(resp.begin(), resp.end(), r.data.begin());
    ep_->send(r);
  }
  std::uint8_t node_;
  std::unique_ptr<can::SimBusEndpoint> ep_;
  std::deque<Exchange> script_;
};

class SdoClientTest : public ::testing::Test {
 protected:
  can::SimBus bus;
  std::unique_ptr<can::SimBusEndpoint> master = bus.connect("master");
  ScriptedServer server{bus, 5};
  SdoClient sdo{*master, 5, fromMillis(20)};
};

TEST_F(SdoClientTest, ExpeditedDownloadOfEachSize) {
  // 0x2F/0x2B/0x27/0x23: ccs=1, n = unused bytes, e=1, s=1.
  server.expect({0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0}, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0});
  server.expect({0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0, 0}, {0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0});
  server.expect({0x23, 0x00, 0x14, 0x01, 0x05, 0x02, 0x00, 0x80},
                {0x60, 0x00, 0x14, 0x01, 0, 0, 0, 0});
  server.expect({0x27, 0x34, 0x12, 0x02, 0xAA, 0xBB, 0xCC, 0},
                {0x60, 0x34, 0x12, 0x02, 0, 0, 0, 0});
  EXPECT_FALSE(sdo.write<std::int8_t>(0x6060, 0, 8));
  EXPECT_FALSE(sdo.write<std::uint16_t>(0x1017, 0, 100));
  EXPECT_FALSE(sdo.write<std::uint32_t>(0x1400, 1, 0x80000205));
  const std::uint8_t three[] = {0xAA, 0xBB, 0xCC};
  EXPECT_FALSE(sdo.download(0x1234, 2, three));
  EXPECT_TRUE(server.done());
  EXPECT_TRUE(server.unexpected.empty());
}

TEST_F(SdoClientTest, ExpeditedUploadOfEachSize) {
  server.expect({0x40, 0x61, 0x60, 0x00, 0, 0, 0, 0}, {0x4F, 0x61, 0x60, 0x00, 0x08, 0, 0, 0});
  server.expect({0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x06, 0, 0});
  server.expect({0x40, 0x64, 0x60, 0x00, 0, 0, 0, 0},
                {0x43, 0x64, 0x60, 0x00, 0xFE, 0xFF, 0xFF, 0xFF});
  std::int8_t mode = 0;
  std::uint16_t sw = 0;
  std::int32_t pos = 0;
  EXPECT_FALSE(sdo.read(0x6061, 0, mode));
  EXPECT_EQ(mode, 8);
  EXPECT_FALSE(sdo.read(0x6041, 0, sw));
  EXPECT_EQ(sw, 0x0637);
  EXPECT_FALSE(sdo.read(0x6064, 0, pos));
  EXPECT_EQ(pos, -2);
  EXPECT_TRUE(server.done());
}

TEST_F(SdoClientTest, SegmentedDownloadTogglesAndMarksTheLastSegment) {
  const Bytes data = {'t', 'a', 'b', 'l', 'e', '-', 't', 'e', 'n', 'n', 'i', 's'};  // 12 bytes
  server.expect({0x21, 0x08, 0x10, 0x00, 12, 0, 0, 0}, {0x60, 0x08, 0x10, 0x00, 0, 0, 0, 0});
  // Segment 1: t=0, n=0, c=0 -> 0x00, 7 bytes.
  server.expect({0x00, 't', 'a', 'b', 'l', 'e', '-', 't'}, {0x20, 0, 0, 0, 0, 0, 0, 0});
  // Segment 2: t=1, n=2 unused, c=1 -> 0x10 | 0x04 | 0x01 = 0x15.
  server.expect({0x15, 'e', 'n', 'n', 'i', 's', 0, 0}, {0x30, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_FALSE(sdo.download(0x1008, 0, data));
  EXPECT_TRUE(server.done());
  EXPECT_TRUE(server.unexpected.empty());
}

TEST_F(SdoClientTest, SegmentedUpload) {
  server.expect({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}, {0x41, 0x08, 0x10, 0x00, 10, 0, 0, 0});
  server.expect({0x60, 0, 0, 0, 0, 0, 0, 0}, {0x00, 'd', 'r', 'i', 'v', 'e', '-', '4'});
  // Last: t=1, n=4 unused -> 0x10 | 0x08 | 0x01 = 0x19.
  server.expect({0x70, 0, 0, 0, 0, 0, 0, 0}, {0x19, '0', '2', '!', 0, 0, 0, 0});
  std::uint8_t buf[32];
  std::size_t size = 0;
  ASSERT_FALSE(sdo.upload(0x1008, 0, buf, size)) << sdo.lastError();
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf), size), "drive-402!");
  EXPECT_TRUE(server.done());
}

TEST_F(SdoClientTest, ServerAbortIsDecoded) {
  server.expect({0x2F, 0x60, 0x60, 0x00, 0x09, 0, 0, 0},
                {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06});
  const std::error_code ec = sdo.write<std::int8_t>(0x6060, 0, 9);
  EXPECT_EQ(ec, SdoErrc::aborted);
  EXPECT_EQ(sdo.lastAbortCode(), 0x06090030U);
  EXPECT_NE(sdo.lastError().find("node 5"), std::string::npos);
  EXPECT_NE(sdo.lastError().find("0x6060:00"), std::string::npos);
  EXPECT_NE(sdo.lastError().find("invalid value for parameter"), std::string::npos)
      << sdo.lastError();
}

TEST_F(SdoClientTest, AbortDuringSegmentedUpload) {
  server.expect({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}, {0x41, 0x08, 0x10, 0x00, 10, 0, 0, 0});
  server.expect({0x60, 0, 0, 0, 0, 0, 0, 0}, {0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x06, 0x06});
  std::uint8_t buf[32];
  std::size_t size = 0;
  EXPECT_EQ(sdo.upload(0x1008, 0, buf, size), SdoErrc::aborted);
  EXPECT_EQ(sdo.lastAbortCode(), 0x06060000U);
  EXPECT_NE(sdo.lastError().find("hardware error"), std::string::npos);
}

TEST_F(SdoClientTest, TimeoutSendsAbortAndSaysSo) {
  server.expect({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}, {});
  std::uint32_t v = 0;
  EXPECT_EQ(sdo.read(0x1000, 0, v), SdoErrc::timeout);
  EXPECT_NE(sdo.lastError().find("timed out"), std::string::npos);
  ASSERT_EQ(server.seen.size(), 2U);  // the request and the client's abort
  EXPECT_EQ(server.seen[1], (Bytes{0x80, 0x00, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05}));
}

TEST_F(SdoClientTest, WrongToggleIsAProtocolErrorWithAbort) {
  server.expect({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}, {0x41, 0x08, 0x10, 0x00, 10, 0, 0, 0});
  server.expect({0x60, 0, 0, 0, 0, 0, 0, 0}, {0x10, 'x', 'x', 'x', 'x', 'x', 'x', 'x'});
  std::uint8_t buf[32];
  std::size_t size = 0;
  EXPECT_EQ(sdo.upload(0x1008, 0, buf, size), SdoErrc::protocol);
  ASSERT_EQ(server.seen.size(), 3U);
  EXPECT_EQ(server.seen[2], (Bytes{0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x03, 0x05}));
}

TEST_F(SdoClientTest, ResponseForAnotherObjectIsRejected) {
  server.expect({0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}, {0x4B, 0x64, 0x60, 0x00, 0x37, 0x06, 0, 0});
  std::uint16_t sw = 0;
  EXPECT_EQ(sdo.read(0x6041, 0, sw), SdoErrc::protocol);
}

TEST_F(SdoClientTest, SizeMismatchAndSmallBuffer) {
  server.expect({0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x06, 0, 0});
  std::uint32_t wide = 0;
  EXPECT_EQ(sdo.read(0x6041, 0, wide), SdoErrc::size_mismatch);
  server.expect({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}, {0x41, 0x08, 0x10, 0x00, 100, 0, 0, 0});
  server.expect({0x80, 0x08, 0x10, 0x00, 0x05, 0x00, 0x04, 0x05}, {});
  std::uint8_t small[8];
  std::size_t size = 0;
  EXPECT_EQ(sdo.upload(0x1008, 0, small, size), SdoErrc::buffer_too_small);
  EXPECT_TRUE(server.done());
}

TEST_F(SdoClientTest, UnrelatedFramesDuringATransferAreHandedOn) {
  std::vector<can::Frame> others;
  sdo.setOtherFrameHandler([&](const can::Frame& f) { others.push_back(f); });
  auto drive = bus.connect("drive");
  drive->send(can::Frame::make(0x705, {0x00}));  // boot-up, queued before the request
  server.expect({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0},
                {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00});
  std::uint32_t type = 0;
  ASSERT_FALSE(sdo.read(0x1000, 0, type));
  EXPECT_EQ(type, 0x00020192U);
  ASSERT_EQ(others.size(), 1U);
  EXPECT_EQ(others[0].id, 0x705U);
}

TEST(SdoAbortText, CoversTheStandardTable) {
  EXPECT_EQ(sdoAbortText(0x06020000), "object does not exist in the object dictionary");
  EXPECT_EQ(sdoAbortText(0x06090011), "sub-index does not exist");
  EXPECT_EQ(sdoAbortText(0x08000022),
            "data cannot be transferred or stored to the application because of the present "
            "device state");
  EXPECT_EQ(sdoAbortText(0x12345678), "unknown abort code");
}

// The whole start-up configuration of one drive, byte for byte as
// drive_setup.hpp documents it (node 5).
TEST_F(SdoClientTest, DriveSetupSequence) {
  auto ack = [](std::uint16_t index, std::uint8_t sub) {
    return Bytes{
        0x60, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0,
        0};
  };
  auto w32 = [&](std::uint16_t i, std::uint8_t s, std::uint32_t v) {
    server.expect({0x23, static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), s,
                   static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
                   static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24)},
                  ack(i, s));
  };
  auto w8 = [&](std::uint16_t i, std::uint8_t s, std::uint8_t v) {
    server.expect(
        {0x2F, static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), s, v, 0, 0, 0},
        ack(i, s));
  };
  server.expect({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0},
                {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00});
  server.expect({0x2B, 0x17, 0x10, 0x00, 50, 0, 0, 0}, ack(0x1017, 0));
  w32(0x1400, 1, 0x80000205);
  w8(0x1600, 0, 0);
  w32(0x1600, 1, 0x60400010);
  w32(0x1600, 2, 0x607A0020);
  w8(0x1600, 0, 2);
  w8(0x1400, 2, 1);
  w32(0x1400, 1, 0x205);
  w32(0x1800, 1, 0x80000185);
  w8(0x1A00, 0, 0);
  w32(0x1A00, 1, 0x60410010);
  w32(0x1A00, 2, 0x60640020);
  w8(0x1A00, 0, 2);
  w8(0x1800, 2, 1);
  w32(0x1800, 1, 0x185);
  w8(0x6060, 0, 8);
  server.expect({0x40, 0x61, 0x60, 0x00, 0, 0, 0, 0}, {0x4F, 0x61, 0x60, 0x00, 8, 0, 0, 0});
  w8(0x60C2, 1, 3);
  w8(0x60C2, 2, 0xFD);
  server.expect({0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}, {0x4B, 0x41, 0x60, 0x00, 0x40, 0x02, 0, 0});
  server.expect({0x40, 0x64, 0x60, 0x00, 0, 0, 0, 0}, {0x43, 0x64, 0x60, 0x00, 0x10, 0x27, 0, 0});
  const DriveSetupResult r = configureCspDrive(sdo, {.heartbeat_period_ms = 50});
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(r.statusword, 0x0240);
  EXPECT_EQ(r.position_counts, 10000);
  EXPECT_TRUE(server.done());
  EXPECT_TRUE(server.unexpected.empty());
}

TEST_F(SdoClientTest, DriveSetupRefusesADriveThatDoesNotConfirmCsp) {
  server.expect({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}, {0x43, 0x00, 0x10, 0x00, 0x91, 0x01, 0, 0});
  const DriveSetupResult r = configureCspDrive(sdo, {});
  EXPECT_NE(r.error.find("not a CiA 402 drive"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("node 5"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace tt::canopen
