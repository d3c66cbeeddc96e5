// motion_node's recording played back by the replay client into a second
// motion_node gives an identical recording (same observations, same timing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tt/link/producer.hpp"
#include "tt/link/replay.hpp"
#include "tt/link/track_file.hpp"
#include "tt/motion_app/motion_node.hpp"
#include "wait_for.hpp"

namespace {

using tt::Nanos;

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tt_rr_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

using tt::testing::waitFor;

/// A MotionNode recording to `path` on its own thread, on an ephemeral port.
class RecordingNode {
 public:
  explicit RecordingNode(const std::string& path) {
    tt::motion_app::MotionNodeSettings s;
    s.link.port = 0;
    s.link.clock_sync_interval = 10 * tt::kNanosPerMilli;
    s.record_path = path;
    s.stats_interval_s = 0;
    s.print_every = 0;
    node_ = std::make_unique<tt::motion_app::MotionNode>(s, clock_, out_);
    thread_ = std::thread([this] { node_->run(stop_); });
    EXPECT_TRUE(waitFor([this] { return node_->consumer().port() != 0; }));
  }
  ~RecordingNode() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::uint16_t port() { return node_->consumer().port(); }
  std::uint64_t received() { return node_->received(); }

 private:
  tt::MonotonicClock clock_;
  std::ostringstream out_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<tt::motion_app::MotionNode> node_;
  std::thread thread_;
};

tt::link::ProducerConfig producerConfig(std::uint16_t port, const std::string& name) {
  tt::link::ProducerConfig p;
  p.port = port;
  p.node_name = name;
  p.reconnect_initial = 10 * tt::kNanosPerMilli;
  return p;
}

TEST(RecordReplay, ReplayOfARecordingRecordsIdentically) {
  const auto first = tempPath("first.tt");
  const auto second = tempPath("second.tt");
  constexpr std::uint64_t kCount = 150;
  {
    RecordingNode node(first);
    tt::OffsetClock vision_clock(3 * tt::kNanosPerSecond);
    tt::link::Producer producer(producerConfig(node.port(), "vision_node"), vision_clock);
    producer.start();
    ASSERT_TRUE(waitFor([&] { return producer.ready(); }));
    for (std::uint64_t s = 1; s <= kCount; ++s) {
      tt::wire::Observation o;
      o.sequence = s;
      o.capture_time = vision_clock.now();
      o.position_m = {-1.3 + 0.015 * static_cast<double>(s), 0.05, 0.2};
      o.num_centres = 2;
      o.centres[0] = {0, 400.0 + static_cast<double>(s), 300.5};
      o.centres[1] = {1, 800.0 - static_cast<double>(s), 310.25};
      o.position_sigma_m = 0.002;
      o.reprojection_error_px = 0.3;
      ASSERT_EQ(producer.publish(o), tt::link::PublishResult::kQueued);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_TRUE(waitFor([&] { return node.received() == kCount; }));
    producer.stop();
  }
  const auto a = tt::link::readAnyTrack(first);
  ASSERT_EQ(a.size(), kCount);
  {
    RecordingNode node(second);
    tt::MonotonicClock replay_clock;
    tt::link::Producer producer(producerConfig(node.port(), "vision_node"), replay_clock);
    producer.start();
    const auto result = tt::link::streamTrack(producer, replay_clock, a, {});
    EXPECT_TRUE(result.connected);
    EXPECT_EQ(result.sent, kCount);
    ASSERT_TRUE(waitFor([&] { return node.received() == kCount; }));
    producer.stop();
  }
  const auto b = tt::link::readAnyTrack(second);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto ea = a[i].observation;
    auto eb = b[i].observation;
    // Everything but the absolute capture times is bit-identical...
    ea.capture_time = eb.capture_time = 0;
    EXPECT_EQ(ea, eb) << i;
    EXPECT_EQ(a[i].producer, b[i].producer);
    if (i == 0) continue;
    // ...and the timing is: sender-clock intervals exactly, motion-clock
    // intervals up to the change of the offset estimate.
    EXPECT_EQ(b[i].observation.capture_time - b[0].observation.capture_time,
              a[i].observation.capture_time - a[0].observation.capture_time)
        << i;
    EXPECT_NEAR(static_cast<double>(b[i].capture_time_motion - b[0].capture_time_motion),
                static_cast<double>(a[i].capture_time_motion - a[0].capture_time_motion), 100e3)
        << i;
  }
  std::filesystem::remove(first);
  std::filesystem::remove(second);
}

TEST(RecordReplay, CsvTrackArrivesAsWritten) {
  const auto csv = tempPath("track.csv");
  const auto rec = tempPath("csv.tt");
  {
    std::ofstream out(csv);
    out << "t,x,y,z\n";
    for (int i = 0; i < 40; ++i) {
      out << 0.004 * i << "," << -1.2 + 0.05 * i << "," << 0.1 << "," << 0.3 - 0.001 * i << "\n";
    }
  }
  const auto track = tt::link::readAnyTrack(csv);
  ASSERT_EQ(track.size(), 40U);
  {
    RecordingNode node(rec);
    tt::MonotonicClock clock;
    tt::link::Producer producer(producerConfig(node.port(), "tt_replay"), clock);
    producer.start();
    tt::link::ReplayOptions fast;
    fast.as_fast_as_possible = true;
    fast.loops = 2;
    const auto result = tt::link::streamTrack(producer, clock, track, fast);
    EXPECT_EQ(result.sent, 80U);
    ASSERT_TRUE(waitFor([&] { return node.received() == 80; }));
    producer.stop();
  }
  const auto got = tt::link::readAnyTrack(rec);
  ASSERT_EQ(got.size(), 80U);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].observation.sequence, i + 1);
    EXPECT_EQ(got[i].observation.position_m, track[i % 40].observation.position_m);
  }
  std::filesystem::remove(csv);
  std::filesystem::remove(rec);
}

}  // namespace
