#include "tt/drive_sim/object_dictionary.hpp"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <vector>

namespace tt::drive_sim {
namespace {

using Bytes = std::vector<std::uint8_t>;

ObjectDictionary sample() {
  ObjectDictionary od;
  od.addNumber(0x1000, 0, DataType::u32, Access::constant, 0x00020192, "device type");
  od.addNumber(0x6040, 0, DataType::u16, Access::rw, 0, "controlword", PdoMapping::rx);
  od.addNumber(0x6064, 0, DataType::i32, Access::ro, -5, "position actual", PdoMapping::tx);
  od.addNumber(0x60C2, 1, DataType::u8, Access::rw, 1, "period", PdoMapping::none, 1, 100);
  od.addNumber(0x60C2, 2, DataType::i8, Access::rw, -3, "index", PdoMapping::none, -6, -1);
  od.addNumber(0x2001, 0, DataType::u32, Access::wo, 0, "password");
  od.addString(0x1008, 0, Access::constant, "drive", 16, "name");
  od.addString(0x2000, 0, Access::rw, "", 8, "label");
  return od;
}

TEST(ObjectDictionary, ReadsLittleEndianValues) {
  ObjectDictionary od = sample();
  std::array<std::uint8_t, 32> out{};
  std::size_t n = 0;
  ASSERT_EQ(od.read(0x1000, 0, out, n), SdoAbort::none);
  EXPECT_EQ(n, 4u);
  EXPECT_EQ(Bytes(out.begin(), out.begin() + 4), (Bytes{0x92, 0x01, 0x02, 0x00}));
  ASSERT_EQ(od.read(0x6064, 0, out, n), SdoAbort::none);
  EXPECT_EQ(Bytes(out.begin(), out.begin() + 4), (Bytes{0xFB, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(od.get(0x6064), -5);  // sign extension
  EXPECT_EQ(od.get(0x60C2, 2), -3);
}

TEST(ObjectDictionary, DistinguishesMissingObjectFromMissingSubindex) {
  ObjectDictionary od = sample();
  std::array<std::uint8_t, 8> out{};
  std::size_t n = 0;
  EXPECT_EQ(od.read(0x1234, 0, out, n), SdoAbort::no_object);
  EXPECT_EQ(od.read(0x60C2, 3, out, n), SdoAbort::no_subindex);
  EXPECT_EQ(od.write(0x1234, 0, Bytes{1}), SdoAbort::no_object);
  EXPECT_EQ(od.write(0x60C2, 0, Bytes{1}), SdoAbort::no_subindex);
}

TEST(ObjectDictionary, EnforcesAccessRights) {
  ObjectDictionary od = sample();
  std::array<std::uint8_t, 8> out{};
  std::size_t n = 0;
  EXPECT_EQ(od.write(0x1000, 0, Bytes{0, 0, 0, 0}), SdoAbort::write_of_read_only);
  EXPECT_EQ(od.write(0x6064, 0, Bytes{0, 0, 0, 0}), SdoAbort::write_of_read_only);
  EXPECT_EQ(od.read(0x2001, 0, out, n), SdoAbort::read_of_write_only);
  EXPECT_EQ(od.write(0x2001, 0, Bytes{1, 2, 3, 4}), SdoAbort::none);
  // The drive's own access ignores the rights: it updates its measurements.
  od.set(0x6064, 0, 1234);
  EXPECT_EQ(od.get(0x6064), 1234);
}

TEST(ObjectDictionary, ChecksLengthAndRange) {
  ObjectDictionary od = sample();
  EXPECT_EQ(od.write(0x6040, 0, Bytes{0x06}), SdoAbort::length_too_low);
  EXPECT_EQ(od.write(0x6040, 0, Bytes{0x06, 0, 0}), SdoAbort::length_too_high);
  EXPECT_EQ(od.write(0x6040, 0, Bytes{0x06, 0x00}), SdoAbort::none);
  EXPECT_EQ(od.get(0x6040), 6);
  EXPECT_EQ(od.write(0x60C2, 1, Bytes{0}), SdoAbort::value_too_low);
  EXPECT_EQ(od.write(0x60C2, 1, Bytes{101}), SdoAbort::value_too_high);
  EXPECT_EQ(od.write(0x60C2, 2, Bytes{0xF9}), SdoAbort::value_too_low);  // -7
  EXPECT_EQ(od.write(0x60C2, 2, Bytes{0x00}), SdoAbort::value_too_high);
  EXPECT_EQ(od.write(0x60C2, 2, Bytes{0xFA}), SdoAbort::none);  // -6
  EXPECT_EQ(od.get(0x60C2, 2), -6);
  EXPECT_EQ(od.get(0x60C2, 1), 1);  // rejected writes left the value alone
}

TEST(ObjectDictionary, StringsHaveVariableLengthUpToCapacity) {
  ObjectDictionary od = sample();
  EXPECT_EQ(od.write(0x2000, 0, Bytes{'a', 'b', 'c'}), SdoAbort::none);
  std::array<std::uint8_t, 32> out{};
  std::size_t n = 0;
  ASSERT_EQ(od.read(0x2000, 0, out, n), SdoAbort::none);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(od.write(0x2000, 0, Bytes(9, 'x')), SdoAbort::length_too_high);
  ASSERT_EQ(od.read(0x1008, 0, out, n), SdoAbort::none);
  EXPECT_EQ(std::string(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)), "drive");
}

TEST(ObjectDictionary, RestoresDefaultsInARange) {
  ObjectDictionary od = sample();
  ASSERT_EQ(od.write(0x6040, 0, Bytes{0x0F, 0x00}), SdoAbort::none);
  ASSERT_EQ(od.write(0x2000, 0, Bytes{'z'}), SdoAbort::none);
  od.restoreDefaults(0x1000, 0x1FFF);
  EXPECT_EQ(od.get(0x6040), 0x0F);  // outside the range: kept
  od.restoreDefaults();
  EXPECT_EQ(od.get(0x6040), 0);
  std::array<std::uint8_t, 8> out{};
  std::size_t n = 9;
  ASSERT_EQ(od.read(0x2000, 0, out, n), SdoAbort::none);
  EXPECT_EQ(n, 0u);
}

TEST(ObjectDictionary, RejectsDuplicateEntries) {
  ObjectDictionary od = sample();
  EXPECT_THROW(od.addNumber(0x6040, 0, DataType::u16, Access::rw, 0, "again"),
               std::invalid_argument);
  EXPECT_THROW(od.addString(0x3000, 0, Access::rw, "", 64, "too long"), std::invalid_argument);
}

class Veto final : public WriteObserver {
 public:
  SdoAbort validateWrite(const ObjectEntry& e,
                         std::span<const std::uint8_t> data) noexcept override {
    return (e.index == 0x6040 && decodeNumber(e.type, data) == 0xFFFF) ? SdoAbort::invalid_value
                                                                       : SdoAbort::none;
  }
  void afterWrite(const ObjectEntry& e) noexcept override { last = e.index; }
  std::uint16_t last = 0;
};

TEST(ObjectDictionary, ObserverCanVetoAndSeesWrites) {
  ObjectDictionary od = sample();
  Veto veto;
  od.setObserver(&veto);
  EXPECT_EQ(od.write(0x6040, 0, Bytes{0xFF, 0xFF}), SdoAbort::invalid_value);
  EXPECT_EQ(veto.last, 0);
  EXPECT_EQ(od.write(0x6040, 0, Bytes{0x06, 0x00}), SdoAbort::none);
  EXPECT_EQ(veto.last, 0x6040);
}

TEST(ObjectDictionary, DescribesEveryAbortCode) {
  EXPECT_EQ(describe(SdoAbort::no_object), "object does not exist in the object dictionary");
  EXPECT_EQ(describe(static_cast<SdoAbort>(0x12345678)), "unknown abort code");
}

}  // namespace
}  // namespace tt::drive_sim
