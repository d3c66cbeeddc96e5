#include "tt/can/candump_log.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace tt::can {
namespace {

std::string format(const Frame& f, std::string_view iface = "vcan0") {
  char buf[kCandumpLineMax + 40];
  const std::size_t n = formatCandumpLine(f, iface, buf, sizeof buf);
  return std::string(buf, n);
}

TEST(CandumpLog, FormatsLikeCandump) {
  Frame f = Frame::make(0x123, {0xDE, 0xAD, 0xBE, 0xEF});
  f.timestamp = 1436509052 * kNanosPerSecond + 249713 * kNanosPerMicro + 999;
  EXPECT_EQ(format(f), "(1436509052.249713) vcan0 123#DEADBEEF\n");
  Frame sync = Frame::make(0x080, {});
  sync.timestamp = 3 * kNanosPerMilli;
  EXPECT_EQ(format(sync, "can1"), "(0000000000.003000) can1 080#\n");
  Frame ext = Frame::make(0x12345678, {0x00});
  ext.extended = true;
  EXPECT_EQ(format(ext).substr(26), "12345678#00\n");
  Frame rtr = Frame::make(0x701, {});
  rtr.rtr = true;
  EXPECT_EQ(format(rtr).substr(26), "701#R\n");
  Frame err = Frame::make(0x40, {0, 0, 0, 0, 0, 0, 0, 0});
  err.error = true;
  EXPECT_EQ(format(err).substr(26), "20000040#0000000000000000\n");
}

TEST(CandumpLog, FormatRefusesTooSmallBuffer) {
  char buf[10];
  EXPECT_EQ(formatCandumpLine(Frame::make(0x1, {1}), "vcan0", buf, sizeof buf), 0U);
}

TEST(CandumpLog, ParsesCandumpLines) {
  auto p = parseCandumpLine("(1436509052.249713) vcan0 123#DEADBEEF\n");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->interface, "vcan0");
  EXPECT_EQ(p->frame, Frame::make(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(p->frame.timestamp, 1436509052249713000LL);
  auto dotted = parseCandumpLine("(0000000001.000000) can0 601#40.41.60.00");
  ASSERT_TRUE(dotted);
  EXPECT_EQ(dotted->frame, Frame::make(0x601, {0x40, 0x41, 0x60, 0x00}));
  auto rtr = parseCandumpLine("(0000000001.000000) can0 701#R");
  ASSERT_TRUE(rtr);
  EXPECT_TRUE(rtr->frame.rtr);
  auto ext = parseCandumpLine("(0000000001.000000) can0 1ABCDEF0#01");
  ASSERT_TRUE(ext);
  EXPECT_TRUE(ext->frame.extended);
  EXPECT_EQ(ext->frame.id, 0x1ABCDEF0U);
  auto err = parseCandumpLine("(0000000001.000000) can0 20000040#0000000000000000");
  ASSERT_TRUE(err);
  EXPECT_TRUE(err->frame.error);
  EXPECT_EQ(err->frame.id, 0x40U);
}

TEST(CandumpLog, RejectsMalformedLinesWithAReason) {
  const char* bad[] = {
      "",
      "1436509052.249713 vcan0 123#00",
      "(1436509052.2497) vcan0 123#00",
      "(abc.249713) vcan0 123#00",
      "(1436509052.249713) vcan0 123",
      "(1436509052.249713) vcan0 1234#00",
      "(1436509052.249713) vcan0 823#00",
      "(1436509052.249713) vcan0 12G#00",
      "(1436509052.249713) vcan0 123#0",
      "(1436509052.249713) vcan0 123#zz",
      "(1436509052.249713) vcan0 123#000102030405060708",
      "(1436509052.249713)",
  };
  for (const char* line : bad) {
    std::string why;
    EXPECT_FALSE(parseCandumpLine(line, &why)) << line;
    EXPECT_FALSE(why.empty()) << line;
  }
}

TEST(CandumpLog, WriterOutputReadsBackAndCanUtilsAcceptIt) {
  const std::string path = std::string(TT_BINARY_DIR) + "/candump_writer_test.log";
  CandumpWriter writer;
  ASSERT_FALSE(writer.open(path, "vcan0"));
  std::vector<Frame> frames;
  for (std::uint8_t i = 0; i < 20; ++i) {
    Frame f =
        Frame::make(0x180 + (i % 7) + 1, {i, 0x27, 0x06, 0, static_cast<std::uint8_t>(i * 9)});
    f.timestamp = 5 * kNanosPerSecond + i * 3 * kNanosPerMilli;
    frames.push_back(f);
    writer.write(f);
  }
  writer.close();
  EXPECT_EQ(writer.linesWritten(), 20U);
  const auto back = readCandumpFile(path);
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(back[i].frame, frames[i]);
    EXPECT_EQ(back[i].frame.timestamp, frames[i].timestamp);
  }
  // can-utils' own parser (log2asc) must read the file: an independent check
  // of the format. Each input frame becomes one "Rx" line of the ASC output.
  const std::string cmd = "log2asc -I " + path + " vcan0 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe.get())) out += buf;
  if (out.find("not found") != std::string::npos) GTEST_SKIP() << "log2asc (can-utils) missing";
  std::istringstream lines(out);
  std::string line;
  int rx = 0;
  while (std::getline(lines, line))
    if (line.find(" Rx ") != std::string::npos) {
      ++rx;
      if (rx == 2) {
        EXPECT_NE(line.find("182"), std::string::npos) << line;
      }
    }
  EXPECT_EQ(rx, 20) << out;
}

TEST(CandumpLog, ReadFileNamesFileAndLineOfAProblem) {
  const std::string path = std::string(TT_BINARY_DIR) + "/candump_bad_test.log";
  {
    std::ofstream out(path);
    out << "(0000000001.000000) vcan0 080#\n\n(0000000001.003000) vcan0 080#XY\n";
  }
  try {
    readCandumpFile(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readCandumpFile(path + ".missing"), std::runtime_error);
}

}  // namespace
}  // namespace tt::can
