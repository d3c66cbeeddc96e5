// The SDO server against the byte sequences of CiA 301 section 7.2.4.3.
#include "tt/drive_sim/sdo_server.hpp"

#include <gtest/gtest.h>

#include <string>

namespace tt::drive_sim {
namespace {

class SdoServerTest : public ::testing::Test {
 protected:
  SdoServerTest() {
    od_.addNumber(0x1000, 0, DataType::u32, Access::constant, 0x00020192, "device type");
    od_.addNumber(0x1017, 0, DataType::u16, Access::rw, 0, "heartbeat");
    od_.addNumber(0x6060, 0, DataType::i8, Access::rw, 0, "mode");
    od_.addNumber(0x607A, 0, DataType::i32, Access::rw, 0, "target");
    od_.addString(0x1008, 0, Access::constant, "tt drive emulator", 32, "name");
    od_.addString(0x2000, 0, Access::rw, "", 24, "label");
    od_.addString(0x2002, 0, Access::constant, "", 8, "empty");
  }

  SdoData request(SdoData req) {
    SdoData resp{};
    answered_ = server_.handle(req, now_, resp);
    return resp;
  }

  static SdoData abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
    return SdoData{0x80,
                   static_cast<std::uint8_t>(index),
                   static_cast<std::uint8_t>(index >> 8),
                   sub,
                   static_cast<std::uint8_t>(code),
                   static_cast<std::uint8_t>(code >> 8),
                   static_cast<std::uint8_t>(code >> 16),
                   static_cast<std::uint8_t>(code >> 24)};
  }

  static std::uint32_t getAbort(const SdoData& d) {
    return d[0] == 0x80
               ? static_cast<std::uint32_t>(d[4] | (d[5] << 8) | (d[6] << 16) | (d[7] << 24))
               : 0;
  }

  ObjectDictionary od_;
  SdoServer server_{od_, kNanosPerSecond};
  Nanos now_ = 0;
  bool answered_ = false;
};

TEST_F(SdoServerTest, ExpeditedUploadOfFourBytes) {
  EXPECT_EQ(request({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}),
            (SdoData{0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  EXPECT_TRUE(answered_);
}

TEST_F(SdoServerTest, ExpeditedUploadSizeBitsFollowTheObject) {
  od_.set(0x6060, 0, 8);
  od_.set(0x1017, 0, 100);
  EXPECT_EQ(request({0x40, 0x60, 0x60, 0x00, 0, 0, 0, 0}),
            (SdoData{0x4F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0}));  // n = 3: one byte
  EXPECT_EQ(request({0x40, 0x17, 0x10, 0x00, 0, 0, 0, 0}),
            (SdoData{0x4B, 0x17, 0x10, 0x00, 100, 0, 0, 0}));  // n = 2: two bytes
}

TEST_F(SdoServerTest, ExpeditedDownloadWithSizeIndicated) {
  EXPECT_EQ(request({0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0}),
            (SdoData{0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(od_.get(0x6060), 8);
  EXPECT_EQ(request({0x23, 0x7A, 0x60, 0x00, 0x18, 0xFC, 0xFF, 0xFF}),
            (SdoData{0x60, 0x7A, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(od_.get(0x607A), -1000);
}

TEST_F(SdoServerTest, ExpeditedDownloadWithoutSizeUsesTheObjectsLength) {
  EXPECT_EQ(request({0x22, 0x17, 0x10, 0x00, 0xE8, 0x03, 0xAA, 0xBB}),
            (SdoData{0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(od_.get(0x1017), 1000);
}

TEST_F(SdoServerTest, AbortsWithTheRightCodes) {
  EXPECT_EQ(request({0x40, 0x34, 0x12, 0x00, 0, 0, 0, 0}), abort(0x1234, 0, 0x06020000));
  EXPECT_EQ(request({0x40, 0x00, 0x10, 0x01, 0, 0, 0, 0}), abort(0x1000, 1, 0x06090011));
  EXPECT_EQ(request({0x23, 0x00, 0x10, 0x00, 1, 2, 3, 4}), abort(0x1000, 0, 0x06010002));
  // Two bytes into a one-byte object; one byte into a two-byte object.
  EXPECT_EQ(request({0x2B, 0x60, 0x60, 0x00, 8, 0, 0, 0}), abort(0x6060, 0, 0x06070012));
  EXPECT_EQ(request({0x2F, 0x17, 0x10, 0x00, 8, 0, 0, 0}), abort(0x1017, 0, 0x06070013));
  // Block download (ccs 6) and block upload (ccs 5) are not offered.
  EXPECT_EQ(request({0xC2, 0x00, 0x20, 0x00, 0, 0, 0, 0}), abort(0x2000, 0, 0x05040001));
  EXPECT_EQ(request({0xA0, 0x08, 0x10, 0x00, 0, 0, 0, 0}), abort(0x1008, 0, 0x05040001));
  // A segment with no transfer in progress.
  EXPECT_EQ(request({0x60, 0, 0, 0, 0, 0, 0, 0})[0], 0x80);
  EXPECT_EQ(getAbort(request({0x00, 0, 0, 0, 0, 0, 0, 0})), 0x05040001u);
}

TEST_F(SdoServerTest, SegmentedUploadOfAString) {
  // "tt drive emulator" is 17 bytes: 7 + 7 + 3.
  EXPECT_EQ(request({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}),
            (SdoData{0x41, 0x08, 0x10, 0x00, 17, 0, 0, 0}));
  EXPECT_EQ(request({0x60, 0, 0, 0, 0, 0, 0, 0}),
            (SdoData{0x00, 't', 't', ' ', 'd', 'r', 'i', 'v'}));
  EXPECT_EQ(request({0x70, 0, 0, 0, 0, 0, 0, 0}),
            (SdoData{0x10, 'e', ' ', 'e', 'm', 'u', 'l', 'a'}));
  // Last segment: toggle 0, n = 4 unused bytes, c = 1 -> 0x09.
  EXPECT_EQ(request({0x60, 0, 0, 0, 0, 0, 0, 0}), (SdoData{0x09, 't', 'o', 'r', 0, 0, 0, 0}));
  EXPECT_FALSE(server_.busy());
}

TEST_F(SdoServerTest, SegmentedUploadOfAnEmptyString) {
  EXPECT_EQ(request({0x40, 0x02, 0x20, 0x00, 0, 0, 0, 0}),
            (SdoData{0x41, 0x02, 0x20, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(request({0x60, 0, 0, 0, 0, 0, 0, 0}), (SdoData{0x0F, 0, 0, 0, 0, 0, 0, 0}));
}

TEST_F(SdoServerTest, SegmentedUploadRejectsARepeatedToggle) {
  request({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0});
  request({0x60, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(request({0x60, 0, 0, 0, 0, 0, 0, 0}), abort(0x1008, 0, 0x05030000));
  EXPECT_FALSE(server_.busy());
}

TEST_F(SdoServerTest, SegmentedDownloadOfAString) {
  // Initiate: segmented, size indicated (0x21), 10 bytes.
  EXPECT_EQ(request({0x21, 0x00, 0x20, 0x00, 10, 0, 0, 0}),
            (SdoData{0x60, 0x00, 0x20, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(request({0x00, 'j', 'o', 'i', 'n', 't', ' ', '4'}),
            (SdoData{0x20, 0, 0, 0, 0, 0, 0, 0}));
  // Last: toggle 1, n = 4, c = 1 -> 0x19.
  EXPECT_EQ(request({0x19, ' ', 'A', 'B', 0, 0, 0, 0}), (SdoData{0x30, 0, 0, 0, 0, 0, 0, 0}));
  std::array<std::uint8_t, 32> out{};
  std::size_t n = 0;
  ASSERT_EQ(od_.read(0x2000, 0, out, n), SdoAbort::none);
  EXPECT_EQ(std::string(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)), "joint 4 AB");
}

TEST_F(SdoServerTest, SegmentedDownloadOfANumber) {
  // A client may use segmented transfer for a 4-byte object.
  request({0x21, 0x7A, 0x60, 0x00, 4, 0, 0, 0});
  EXPECT_EQ(request({0x07, 0x10, 0x27, 0x00, 0x00, 0, 0, 0}), (SdoData{0x20, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(od_.get(0x607A), 10000);
}

TEST_F(SdoServerTest, SegmentedDownloadChecksSizeToggleAndAccess) {
  EXPECT_EQ(request({0x21, 0x00, 0x20, 0x00, 30, 0, 0, 0}), abort(0x2000, 0, 0x06070012));
  EXPECT_EQ(request({0x21, 0x08, 0x10, 0x00, 5, 0, 0, 0}), abort(0x1008, 0, 0x06010002));
  request({0x21, 0x00, 0x20, 0x00, 10, 0, 0, 0});
  EXPECT_EQ(request({0x10, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}), abort(0x2000, 0, 0x05030000));
  // Indicated 10 bytes, delivered 7.
  request({0x21, 0x00, 0x20, 0x00, 10, 0, 0, 0});
  EXPECT_EQ(request({0x01, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}), abort(0x2000, 0, 0x06070010));
  // More than the object holds, size not indicated.
  request({0x20, 0x00, 0x20, 0x00, 0, 0, 0, 0});
  for (std::uint8_t t = 0; t < 3; ++t)
    request({static_cast<std::uint8_t>((t & 1) << 4), 1, 2, 3, 4, 5, 6, 7});
  EXPECT_EQ(request({0x11, 1, 2, 3, 4, 5, 6, 7}), abort(0x2000, 0, 0x06070012));
}

TEST_F(SdoServerTest, ClientAbortEndsTheTransferSilently) {
  request({0x21, 0x00, 0x20, 0x00, 10, 0, 0, 0});
  ASSERT_TRUE(server_.busy());
  request({0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x04, 0x05});
  EXPECT_FALSE(answered_);
  EXPECT_FALSE(server_.busy());
}

TEST_F(SdoServerTest, StalledTransferTimesOut) {
  request({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0});
  SdoData resp{};
  EXPECT_FALSE(server_.poll(kNanosPerSecond / 2, resp));
  ASSERT_TRUE(server_.poll(kNanosPerSecond, resp));
  EXPECT_EQ(resp, abort(0x1008, 0, 0x05040000));
  EXPECT_FALSE(server_.busy());
}

TEST_F(SdoServerTest, ShortRequestsArePaddedNotCrashed) {
  SdoData resp{};
  const std::uint8_t one[1] = {0x40};
  EXPECT_TRUE(server_.handle(one, 0, resp));
  EXPECT_EQ(resp[0], 0x80);  // object 0x0000 does not exist
  EXPECT_FALSE(server_.handle(std::span<const std::uint8_t>{}, 0, resp));
}

}  // namespace
}  // namespace tt::drive_sim
