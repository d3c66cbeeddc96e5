// motion_node's log plumbing (motion_node/app): the SPSC ring that takes the
// feedback rows off the servo thread, the CSV writer and the JSON strings of
// --stats-json; and sim/world's readers of those logs (the world clock).
#include "tt/world/motion_logs.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "tt/motion_app/csv_log.hpp"
#include "tt/motion_app/json_text.hpp"
#include "tt/motion_app/spsc_ring.hpp"
#include "tt/world/truth_file.hpp"

namespace {

namespace fs = std::filesystem;
using tt::motion_app::CsvLog;
using tt::motion_app::SpscRing;

struct Row {
  std::int64_t t;
  double q[7];
};

class MotionLogFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tt_motion_logs_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

}  // namespace

TEST(SpscRing, KeepsOrderDropsWhenFullAndCountsTheDrops) {
  SpscRing<Row> ring(3);
  EXPECT_EQ(ring.capacity(), 3U);
  for (std::int64_t i = 0; i < 5; ++i) ring.push(Row{i, {}});
  EXPECT_EQ(ring.dropped(), 2U);
  Row r{};
  for (std::int64_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(ring.pop(r));
    EXPECT_EQ(r.t, i);
  }
  EXPECT_FALSE(ring.pop(r));
  EXPECT_TRUE(ring.push(Row{9, {}}));  // room again after the pops
  ASSERT_TRUE(ring.pop(r));
  EXPECT_EQ(r.t, 9);
}

TEST(SpscRing, TwoThreadsSeeEveryRowOnceInOrder) {
  SpscRing<Row> ring(64);
  constexpr std::int64_t kRows = 200000;
  std::thread producer([&ring] {
    for (std::int64_t i = 0; i < kRows;) {
      Row row{i, {}};
      row.q[6] = static_cast<double>(i) * 0.5;
      if (ring.push(row)) ++i;  // a full ring drops: retry the same row
    }
  });
  std::int64_t expected = 0;
  Row r{};
  while (expected < kRows) {
    if (!ring.pop(r)) continue;
    ASSERT_EQ(r.t, expected);
    ASSERT_EQ(r.q[6], static_cast<double>(expected) * 0.5);
    ++expected;
  }
  producer.join();
  EXPECT_FALSE(ring.pop(r));
}

TEST_F(MotionLogFiles, CsvLogWritesHeaderAndRowsAndCountsThem) {
  {
    CsvLog log(path("a.csv"), "t_ns,x");
    for (int i = 0; i < 3000; ++i) {  // more than one 64 KiB block
      log.append("{},{:.3f}", 1000 + i, i * 0.25);
      log.endRow();
    }
    EXPECT_EQ(log.rows(), 3000U);
    EXPECT_EQ(log.errors(), 0U);
  }
  std::ifstream in(path("a.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_ns,x");
  int n = 0;
  for (; std::getline(in, line); ++n) {
    EXPECT_EQ(line, fmt::format("{},{:.3f}", 1000 + n, n * 0.25));
  }
  EXPECT_EQ(n, 3000);
}

TEST_F(MotionLogFiles, CsvLogRefusesAnUnwritablePathNamingIt) {
  try {
    CsvLog log((dir_ / "no/such/dir/x.csv").string(), "h");
    FAIL() << "opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dir/x.csv"), std::string::npos) << e.what();
  }
}

TEST(JsonString, EscapesQuotesBackslashesAndControlBytes) {
  EXPECT_EQ(tt::motion_app::jsonString("vision_node"), "\"vision_node\"");
  EXPECT_EQ(tt::motion_app::jsonString("a\"b\\c\n\x01\xff"),
            "\"a\\\"b\\\\c\\u000a\\u0001\\u00ff\"");
}

TEST_F(MotionLogFiles, FeedbackLogMovesMotionClockStampsOntoTheWorldClock) {
  std::ofstream(path("fb.csv")) << "t_ns,q1,q2,q3,q4,q5,q6,q7,r1,r2,r3,r4,r5,r6,r7\n"
                                << "5000000000,0,0,0,0,0,0,0.5,0,0,0,0,0,0,0.25\n"
                                << "5003000000,0,0,0,0,0,0,0.6,0,0,0,0,0,0,0.35\n";
  const auto log = tt::world::readFeedbackLog(path("fb.csv"), 4'000'000'000);
  ASSERT_EQ(log.measured.size(), 2U);
  ASSERT_EQ(log.reference.size(), 2U);
  EXPECT_DOUBLE_EQ(log.measured[0].t, 1.0);
  EXPECT_DOUBLE_EQ(log.measured[1].t, 1.003);
  EXPECT_DOUBLE_EQ(log.measured[1].q[6], 0.6);
  EXPECT_DOUBLE_EQ(log.reference[1].q[6], 0.35);
  // Without references.
  std::ofstream(path("q.csv")) << "t_ns,q1,q2,q3,q4,q5,q6,q7\n1,1,2,3,4,5,6,7\n";
  EXPECT_TRUE(tt::world::readFeedbackLog(path("q.csv"), 0).reference.empty());
}

TEST_F(MotionLogFiles, BadMotionLogsAreErrorsNamingFileAndLine) {
  const auto expectError = [](auto read, const std::string& fragment) {
    try {
      read();
      ADD_FAILURE() << "no error, expected " << fragment;
    } catch (const tt::world::TruthFileError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  std::ofstream(path("short.csv")) << "t_ns,q1,q2,q3,q4,q5,q6,q7\n1,2,3\n";
  expectError([&] { (void)tt::world::readFeedbackLog(path("short.csv"), 0); },
              "short.csv:2: 3 fields, expected 8");
  std::ofstream(path("float.csv")) << "t_ns,q1,q2,q3,q4,q5,q6,q7\n1.5,1,2,3,4,5,6,7\n";
  expectError([&] { (void)tt::world::readFeedbackLog(path("float.csv"), 0); },
              "float.csv:2: '1.5' is not a time in integer nanoseconds");
  std::ofstream(path("back.csv"))
      << "t_ns,q1,q2,q3,q4,q5,q6,q7\n9,1,2,3,4,5,6,7\n8,1,2,3,4,5,6,7\n";
  expectError([&] { (void)tt::world::readFeedbackLog(path("back.csv"), 0); },
              "back.csv:3: time goes back");
  std::ofstream(path("ball.csv"))
      << "t_ns,kind,x,y,z,state,prediction,stroke_t_ns,stroke_x,stroke_y,stroke_z,skip\n"
      << "1,jump,,,,idle,,,,,,none\n";
  expectError([&] { (void)tt::world::readBallLog(path("ball.csv"), 0); },
              "ball.csv:2: kind 'jump' is not obs, plan or state");
  std::ofstream(path("epoch.txt")) << "soon\n";
  expectError([&] { (void)tt::world::readWorldEpoch(path("epoch.txt")); }, "epoch.txt:1");
  std::ofstream(path("stats.json")) << "{\"pipeline\": {}}\n";
  expectError([&] { (void)tt::world::readMotionStats(path("stats.json")); }, "no 'link'");
}

TEST_F(MotionLogFiles, BallLogAndStatsRoundTrip) {
  std::ofstream(path("ball.csv"))
      << "t_ns,kind,x,y,z,state,prediction,stroke_t_ns,stroke_x,stroke_y,stroke_z,skip\n"
      << "2000000000,obs,-1.0,0.1,0.3,tracking,ok,2700000000,1.25,0.2,0.25,none\n"
      << "2000000000,plan,1.2,0.2,0.25,tracking,,2700000000,,,,none\n"
      << "2004000000,state,,,,striking,,,,,,none\n";
  const auto rows = tt::world::readBallLog(path("ball.csv"), 1'000'000'000);
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_EQ(rows[0].kind, tt::world::BallLogKind::kObservation);
  EXPECT_DOUBLE_EQ(rows[0].t, 1.0);
  EXPECT_DOUBLE_EQ(rows[0].stroke_t.value(), 1.7);
  EXPECT_DOUBLE_EQ(rows[0].stroke->y(), 0.2);
  EXPECT_EQ(rows[1].kind, tt::world::BallLogKind::kPlan);
  EXPECT_FALSE(rows[1].stroke.has_value());
  EXPECT_EQ(rows[2].state, "striking");
  EXPECT_FALSE(rows[2].position.has_value());
  EXPECT_EQ(tt::world::ballLogWindow(rows, 1.0, 1.004).size(), 2U);

  std::ofstream(path("stats.json"))
      << R"({"motion_clock_ns": 5, "link": {"state": "listening", "received": 10, "producers": [)"
      << R"({"name": "tt_replay", "clock_offset_ns": 7, "delivered": 2}, )"
      << R"({"name": "vision_node", "clock_offset_ns": -1234, "delivered": 8}]}, )"
      << R"("can": {"bus": "sim", "interface": "in-process simulated bus", "state": "stopped", )"
      << R"("cycles": 100, "missed_tpdos": 0, "stop_reason": "requested", "feedback_rows": 90}, )"
      << R"("pipeline": {"observations": 10, "tracked": 1, "plans": 3, "struck": 1, "latency": )"
      << R"({"estimate": {"count": 10, "p50_us": 4.5, "p99_us": 9.0, "max_us": 12.0}, )"
      << R"("observation_to_bus": {"count": 3, "p50_us": 900.0, "p99_us": 1500.0, "max_us": 1600.0}}}})"
      << "\n";
  const auto s = tt::world::readMotionStats(path("stats.json"));
  EXPECT_EQ(s.producer.value_or(""), "vision_node");
  EXPECT_EQ(s.producer_clock_offset_ns, -1234);
  EXPECT_EQ(s.can_bus, "sim");
  EXPECT_EQ(s.feedback_rows, 90U);
  ASSERT_EQ(s.stages.size(), 2U);
  EXPECT_EQ(s.stages[1].name, "observation_to_bus");
  EXPECT_DOUBLE_EQ(s.stages[1].p50_us, 900.0);
  const std::string text = tt::world::formatMotionStats(s);
  EXPECT_NE(text.find("CAN bus                         sim (in-process simulated bus)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("goal median <= 2000 us"), std::string::npos) << text;
}

TEST_F(MotionLogFiles, WorldEpochIsOneInteger) {
  std::ofstream(path("e.txt")) << "123456789012\n";
  EXPECT_EQ(tt::world::readWorldEpoch(path("e.txt")), 123456789012);
}
