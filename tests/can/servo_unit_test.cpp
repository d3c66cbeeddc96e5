// Servo pieces without a bus: configuration, the reference limiter, the
// trajectory streamer, statistics.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <thread>

#include "tt/core/config.hpp"
#include "tt/servo/cycle_stats.hpp"
#include "tt/servo/reference_limiter.hpp"
#include "tt/servo/reference_source.hpp"
#include "tt/servo/servo_config.hpp"

namespace tt::servo {
namespace {

const std::string kCanYaml = std::string(TT_CONFIG_DIR) + "/can.yaml";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Writes a modified copy of can.yaml (next to a copy of robot.yaml) and
// returns the loader's error message, or "" if it loaded.
std::string loadModified(const std::string& from, const std::string& to) {
  const auto dir = std::filesystem::path(TT_BINARY_DIR) / "servo_config_test";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(TT_CONFIG_DIR) + "/robot.yaml", dir / "robot.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::string text = readFile(kCanYaml);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const auto path = (dir / "can.yaml").string();
  std::ofstream(path) << text;
  try {
    loadServoConfig(path);
    return "";
  } catch (const config::ConfigError& e) {
    return e.what();
  }
}

TEST(ServoConfig, DefaultsLoadWithLimitsFromTheArmModel) {
  const ServoConfig c = loadServoConfig(kCanYaml);
  EXPECT_EQ(c.bus, "sim");
  EXPECT_EQ(c.period, 3 * kNanosPerMilli);
  EXPECT_EQ(c.lead_cycles, 3);
  EXPECT_EQ(c.cycle_time_every, 1);
  ASSERT_EQ(c.joint_count, 7U);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(c.joints[i].node_id, i + 1);
    EXPECT_LT(c.joints[i].min_rad, c.joints[i].max_rad);
    EXPECT_GT(c.joints[i].max_velocity, 0);
    EXPECT_GT(c.joints[i].max_acceleration, 0);
  }
  // robot.yaml: the elbow's range starts at 0.
  EXPECT_EQ(c.joints[3].name, "elbow");
  EXPECT_EQ(c.joints[3].min_rad, 0.0);
}

TEST(ServoConfig, ErrorsNameKeyAndValue) {
  EXPECT_NE(loadModified("node_id: 2,", "node_id: 1,").find("node_id"), std::string::npos);
  EXPECT_NE(loadModified("bus: sim", "bus: ethercat").find("ethercat"), std::string::npos);
  EXPECT_NE(loadModified("interpolation_period_ms: 3", "interpolation_period_ms: 4")
                .find("interpolation_period_ms"),
            std::string::npos);
  EXPECT_NE(loadModified("name: elbow,", "name: knee,").find("knee"), std::string::npos);
  EXPECT_NE(loadModified("tpdo_wait_us: 1500", "tpdo_wait_us: 4000").find("tpdo_wait_us"),
            std::string::npos);
  EXPECT_NE(loadModified("bitrate: 1000000", "bitrate: 1000000\n  bitrat: 5").find("bitrat"),
            std::string::npos);
  EXPECT_NE(loadModified("direction: 1, zero_offset_counts: 0}\n  - {name: shoulder_pitch",
                         "direction: 0, zero_offset_counts: 0}\n  - {name: shoulder_pitch")
                .find("direction"),
            std::string::npos);
  EXPECT_NE(loadModified("limits_file: robot.yaml", "limits_file: nosuch.yaml").find("nosuch.yaml"),
            std::string::npos);
  EXPECT_EQ(loadModified("amplitude_rad: 0.2", "amplitude_rad: 0.3"), "");
  EXPECT_NE(loadModified("cycle_time_every_cycles: 1", "cycle_time_every_cycles: 0")
                .find("cycle_time_every_cycles"),
            std::string::npos);
  EXPECT_EQ(loadModified("  cycle_time_every_cycles: 1\n", ""), "");  // optional
}

ServoConfig limiterConfig() {
  ServoConfig c;
  c.joint_count = 2;
  c.period = 3 * kNanosPerMilli;
  c.joints[0] = {"a", 1, {}, -1.0, 1.0, 2.0, 20.0};
  c.joints[1] = {"b", 2, {}, 0.0, 2.5, 5.0, 50.0};
  return c;
}

TEST(ReferenceLimiter, RandomDemandsNeverBreakAnyLimit) {
  const ServoConfig c = limiterConfig();
  ReferenceLimiter lim(c);
  lim.reset({0.0, 1.0});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> wild(-5, 5);
  const double dt = 0.003;
  JointVector prev_q = lim.position();
  JointVector prev_v{};
  for (int k = 0; k < 20000; ++k) {
    JointVector want{wild(rng), wild(rng)};
    if (k % 97 == 0) want[0] = std::nan("");
    lim.step(want);
    for (std::size_t i = 0; i < 2; ++i) {
      const auto& j = c.joints[i];
      const double q = lim.position()[i];
      const double v = (q - prev_q[i]) / dt;
      EXPECT_GE(q, j.min_rad - 1e-12);
      EXPECT_LE(q, j.max_rad + 1e-12);
      EXPECT_LE(std::abs(v), j.max_velocity + 1e-9);
      EXPECT_LE(std::abs(v - prev_v[i]), j.max_acceleration * dt + 1e-9) << k;
      prev_v[i] = v;
    }
    prev_q = lim.position();
  }
}

TEST(ReferenceLimiter, StepDemandGivesTheTrapezoidOfTheClosedForm) {
  const ServoConfig c = limiterConfig();
  ReferenceLimiter lim(c);
  lim.reset({-0.9, 0.0});
  // From rest, a = 20 rad/s^2 reaches v = 2 rad/s after 0.1 s: 0.1 m of travel.
  int steps = 0;
  while (lim.velocity()[0] < 2.0 - 1e-9 && steps < 1000) {
    lim.step({0.9, 0.0});
    ++steps;
  }
  EXPECT_NEAR(steps * 0.003, 0.1, 0.0031);
  EXPECT_NEAR(lim.position()[0], -0.9 + 0.5 * 20 * 0.1 * 0.1, 0.01);
  // It arrives at 0.9 without overshoot and comes to rest.
  for (int k = 0; k < 2000; ++k) lim.step({0.9, 0.0});
  EXPECT_NEAR(lim.position()[0], 0.9, 1e-9);
  EXPECT_NEAR(lim.velocity()[0], 0.0, 1e-9);
}

TEST(ReferenceLimiter, DecelerationToHoldStopsInVOverA) {
  const ServoConfig c = limiterConfig();
  ReferenceLimiter lim(c);
  lim.reset({-0.5, 0.5});
  for (int k = 0; k < 200; ++k) lim.step({1.0, 2.4});
  const double v0 = lim.velocity()[0];
  ASSERT_NEAR(v0, 2.0, 1e-9);
  const double q0 = lim.position()[0];
  int steps = 0;
  while (!lim.decelerate() && steps < 1000) ++steps;
  // v0 / a = 0.1 s; distance v0^2 / (2a) = 0.1 rad (discrete: within one step).
  EXPECT_NEAR((steps + 1) * 0.003, v0 / 20.0, 0.0061);
  EXPECT_NEAR(lim.position()[0] - q0, v0 * v0 / 40.0, 2.0 * 0.003 * v0);
  EXPECT_EQ(lim.maxSpeed(), 0.0);
}

// The servo thread writes its statistics while motion_node's main thread
// prints them: every value a reader sees is whole and counters never go
// back (and ThreadSanitizer, scripts/build.sh tsan, sees no race here).
TEST(CycleStats, ReadWhileTheServoThreadWritesSeesWholeGrowingValues) {
  CycleStats stats(1024);
  constexpr int kCycles = 200000;
  std::atomic<bool> done{false};
  std::thread servo([&] {
    for (int k = 1; k <= kCycles; ++k) {
      stats.period.add(3'000'000 + k % 1000);
      ++stats.counters.cycles;
      stats.counters.missed_tpdos += 2;
    }
    done.store(true);
  });
  std::uint64_t last_cycles = 0;
  int reads = 0;
  while (!done.load() || reads == 0) {
    const std::uint64_t cycles = stats.counters.cycles;
    EXPECT_GE(cycles, last_cycles);
    last_cycles = cycles;
    const auto summary = stats.period.summary();
    if (summary.count > 0) {
      EXPECT_GE(summary.min, 3'000'000);  // never a half-written sample
      EXPECT_LT(summary.max, 3'001'000);
    }
    ++reads;
  }
  servo.join();
  EXPECT_EQ(stats.counters.cycles.load(), static_cast<std::uint64_t>(kCycles));
  EXPECT_EQ(stats.counters.missed_tpdos.load(), 2U * kCycles);
  EXPECT_EQ(stats.period.size(), 1024U);  // the ring keeps the last 1024
  const auto last = stats.period.summary();
  EXPECT_EQ(last.max, 3'000'999);
  EXPECT_EQ(last.min, 3'000'000);
}

TEST(ReferenceLimiter, ResumedFromItsStateContinuesIdentically) {
  const ServoConfig c = limiterConfig();
  ReferenceLimiter original(c);
  original.reset({-0.8, 0.2});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> wild(-3, 3);
  for (int k = 0; k < 40; ++k) original.step({wild(rng), wild(rng)});
  ASSERT_GT(original.maxSpeed(), 0.5);  // mid-motion
  ReferenceLimiter resumed(c);
  resumed.reset(original.position(), original.velocity());
  for (int k = 0; k < 500; ++k) {
    const JointVector want{wild(rng), wild(rng)};
    const JointVector a = original.step(want);
    const JointVector b = resumed.step(want);
    EXPECT_EQ(a[0], b[0]) << k;
    EXPECT_EQ(a[1], b[1]) << k;
  }
  // Resumed at full speed towards a hold, it brakes at the acceleration
  // limit instead of stopping dead.
  ReferenceLimiter moving(c);
  moving.reset({0.0, 1.0}, {2.0, 0.0});
  moving.step({0.0, 1.0});
  EXPECT_NEAR(moving.velocity()[0], 2.0 - 20.0 * 0.003, 1e-12);
}

TEST(JointTrajectoryStreamer, TestTrajectoryIsTheConfiguredCosine) {
  ServoConfig c = loadServoConfig(kCanYaml);
  auto s = JointTrajectoryStreamer::testTrajectory(c);
  JointVector start{};
  for (std::size_t i = 0; i < 7; ++i) start[i] = 0.1 * static_cast<double>(i);
  s.begin(start);
  EXPECT_GE(s.duration(), fromSeconds(c.test_duration_s));
  EXPECT_LT(s.duration(), fromSeconds(c.test_duration_s) + c.period);
  for (double t : {0.0, 0.1234, 0.5, 0.77, 1.9}) {
    JointVector q{};
    ASSERT_TRUE(s.sample(fromSeconds(t), q));
    const double want = c.test_amplitude * 0.5 * (1 - std::cos(2 * M_PI * t / c.test_period_s));
    for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(q[i] - start[i], want, 2e-5) << t;
  }
  // Held at the end.
  JointVector end{}, later{};
  s.sample(s.duration(), end);
  s.sample(s.duration() + kNanosPerSecond, later);
  EXPECT_EQ(end, later);
  EXPECT_THROW(JointTrajectoryStreamer({}, 1, 7), std::invalid_argument);
}

TEST(SampleRing, PercentilesOfAKnownSet) {
  SampleRing r(1000);
  for (int i = 1; i <= 1000; ++i) r.add(i);
  const auto s = r.summary();
  EXPECT_EQ(s.count, 1000U);
  EXPECT_EQ(s.p50, 501);
  EXPECT_EQ(s.p99, 990);
  EXPECT_EQ(s.max, 1000);
  EXPECT_DOUBLE_EQ(s.mean, 500.5);
  r.add(5000);  // overwrites the oldest
  EXPECT_EQ(r.summary().max, 5000);
  EXPECT_EQ(r.summary().min, 2);
}

}  // namespace
}  // namespace tt::servo
