// scripts/main_job.sh as a user runs it, with 3 serves and a fixed seed: every
// process ran, the logs and PNGs exist, the summary parses, and what does not
// depend on the play is checked: 3 serves, joint feedback covering every
// serve's flight, observations of every serve, the latency stages reported.
// (How well the robot plays is the figure of docs/benchmarks/rally.md.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "tt/world/motion_logs.hpp"
#include "tt/world/truth_file.hpp"
#include "tt/world/world_config.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kSource = fs::path(TT_CONFIG_DIR).parent_path();

struct CommandResult {
  int status = -1;
  std::string output;
};

CommandResult runCommand(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    r.output.append(buffer.data(), n);
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The integer after `label` (and spaces) in the summary, or -1.
int summaryCount(const std::string& summary, const std::string& label) {
  const auto at = summary.find(label);
  if (at == std::string::npos) return -1;
  return std::atoi(summary.c_str() + at + label.size());
}

bool isPng(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 8> magic{};
  in.read(magic.data(), magic.size());
  return in && std::string(magic.data(), 8) == "\x89PNG\r\n\x1a\n";
}

std::vector<std::vector<std::string>> readCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

class MainJob : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = fs::temp_directory_path() / ("tt_main_job_" + std::to_string(::getpid()));
    fs::remove_all(out_);
    // A port of its own, so a developer's running motion_node does not clash.
    const int port = 47900 + ::getpid() % 90;
    result_ =
        runCommand("TT_BUILD_DIR=" + std::string(TT_BINARY_DIR) + " " +
                   (kSource / "scripts/main_job.sh").string() + " --serves 3 --seed 7 --port " +
                   std::to_string(port) + " --out " + out_.string());
  }
  static void TearDownTestSuite() { fs::remove_all(out_); }

  static fs::path out_;
  static CommandResult result_;
};
fs::path MainJob::out_;
CommandResult MainJob::result_;

void checkProcessesLogsAndPlots(const CommandResult& run, const fs::path& out) {
  ASSERT_EQ(run.status, 0) << run.output;
  const auto& o = run.output;
  EXPECT_NE(o.find("main_job: serve 3 of 3"), std::string::npos) << o;
  EXPECT_NE(o.find("=== rally summary"), std::string::npos) << o;
  EXPECT_NE(o.find("main_job: done"), std::string::npos) << o;
  // Each process left its log, and motion_node and vision_node really talked.
  for (const char* log : {"world_sim_serve", "motion_node", "vision_node", "world_sim_score"}) {
    EXPECT_TRUE(fs::exists(out / "logs" / (std::string(log) + ".log"))) << log;
  }
  const std::string motion = slurp(out / "logs/motion_node.log");
  EXPECT_NE(motion.find("motion_node: listening"), std::string::npos) << motion;
  EXPECT_NE(motion.find("motion_node: final statistics"), std::string::npos) << motion;
  EXPECT_NE(motion.find("producer 'vision_node'"), std::string::npos) << motion;
  for (const char* png : {"_side.png", "_top.png", "_joints.png"}) {
    bool found = false;
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      if (name.starts_with("serve_") && name.ends_with(png)) {
        found = true;
        EXPECT_TRUE(isPng(e.path())) << name;
        EXPECT_NE(o.find(e.path().string()), std::string::npos) << "PNG path not printed: " << name;
      }
    }
    EXPECT_TRUE(found) << png;
  }
}

void checkSummaryBusAndLatencyStages(const CommandResult& run, const fs::path& out) {
  ASSERT_EQ(run.status, 0) << run.output;
  const std::string summary = slurp(out / "summary.txt");
  EXPECT_EQ(summaryCount(summary, "serves  "), 3) << summary;
  EXPECT_EQ(summaryCount(summary, "with drive feedback"), 3) << summary;
  EXPECT_EQ(summaryCount(summary, "serves with observations"), 3) << summary;
  const bool sim = summary.find("CAN bus                         sim (in-process simulated bus)") !=
                   std::string::npos;
  const bool vcan =
      summary.find("CAN bus                         socketcan (vcan0)") != std::string::npos;
  EXPECT_TRUE(sim != vcan) << summary;
  EXPECT_EQ(vcan, fs::exists("/sys/class/net/vcan0")) << summary;
  for (const char* stage : {"estimate", "plan", "publish_to_bus", "observation_to_bus"}) {
    EXPECT_NE(summary.find(std::string("latency ") + stage), std::string::npos) << summary;
  }

  const auto stats = tt::world::readMotionStats((out / "motion_stats.json").string());
  EXPECT_EQ(stats.producer.value_or(""), "vision_node");
  EXPECT_GT(stats.observations, 3U * 20U);  // about 60 frames of each incoming flight
  EXPECT_EQ(stats.servo_state, "stopped");
  // The end is a requested stop. On the in-process bus the drives answer
  // inside the exchange, so a loaded host delays cycles but never loses a
  // TPDO (issue 13); on vcan0 the emulator is its own process and a late
  // TPDO is a safety stop the servo recovers from (the main job runs
  // servo recovery automatic).
  if (sim) {
    EXPECT_EQ(stats.stop_reason, "stop requested");
  } else {
    EXPECT_TRUE(stats.stop_reason == "stop requested" || stats.stop_reason == "TPDO missing")
        << stats.stop_reason;
  }
  EXPECT_GT(stats.feedback_rows, 0U);
  EXPECT_LE(stats.feedback_rows, stats.servo_cycles);  // one per cycle once enabled

  // outcomes.csv: one row per serve, each with observations.
  const auto rows = readCsv(out / "outcomes.csv");
  ASSERT_EQ(rows.size(), 4U);
  ASSERT_EQ(rows[0].back(), "plans");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), rows[0].size());
    EXPECT_GT(std::stoi(rows[i][rows[0].size() - 2]), 20) << "serve " << i - 1;
  }
}

void checkFeedbackAndObservations(const CommandResult& run, const fs::path& out) {
  ASSERT_EQ(run.status, 0) << run.output;
  const auto config = tt::world::loadWorldConfig((out / "world.yaml").string());
  const auto serves = tt::world::readServes((out / "serves.csv").string());
  ASSERT_EQ(serves.size(), 3U);
  const auto stats = tt::world::readMotionStats((out / "motion_stats.json").string());
  const std::int64_t epoch = tt::world::readWorldEpoch((out / "world_epoch_ns.txt").string()) -
                             stats.producer_clock_offset_ns;
  const auto feedback = tt::world::readFeedbackLog((out / "feedback.csv").string(), epoch);
  ASSERT_FALSE(feedback.measured.empty());
  EXPECT_EQ(feedback.reference.size(), feedback.measured.size());
  EXPECT_EQ(feedback.measured.size(), stats.feedback_rows);
  const auto balls = tt::world::readBallLog((out / "ball_log.csv").string(), epoch);
  const auto truth = tt::world::readTruth((out / "truth.csv").string());
  // The true ball of `serve` at world time t (nearest 1 ms truth sample).
  const auto trueAt = [&truth](int serve, double t) -> std::optional<tt::ball::Vec3> {
    const tt::world::TruthSample* best = nullptr;
    for (const auto& x : truth) {
      if (x.serve != serve) continue;
      if (best == nullptr || std::abs(x.sample.state.t - t) < std::abs(best->sample.state.t - t))
        best = &x;
    }
    if (best == nullptr || std::abs(best->sample.state.t - t) > 0.001) return std::nullopt;
    return best->sample.state.position;
  };
  for (const auto& s : serves) {
    // Feedback from before the launch to after the ball passed the robot,
    // one row per servo cycle, in order. How regular the rows are is the
    // host's doing (a descheduled cycle is skipped, not caught up): the
    // longest gap is printed, not asserted.
    const double begin = s.launch.t;
    const double end = s.launch.t + config.truth_duration_s;
    const auto window = tt::world::jointWindow(feedback.measured, begin - 0.1, end + 0.1);
    ASSERT_FALSE(window.empty()) << "serve " << s.index;
    EXPECT_LE(window.front().t, begin) << "serve " << s.index;
    EXPECT_GE(window.back().t, end) << "serve " << s.index;
    double gap = 0;
    for (std::size_t i = 1; i < window.size(); ++i) {
      EXPECT_GT(window[i].t, window[i - 1].t) << "serve " << s.index << " row " << i;
      gap = std::max(gap, window[i].t - window[i - 1].t);
    }
    std::printf("[ figure ] main job serve %d: %zu feedback rows, longest gap %.1f ms\n", s.index,
                window.size(), gap * 1e3);
    // Observations of this serve, on the world clock, near the true ball.
    // A wrong clock mapping shows as an error of speed x offset (6 mm per ms).
    int observed = 0;
    std::vector<double> errors;
    for (const auto& r : tt::world::ballLogWindow(balls, begin, begin + config.serve_interval_s)) {
      if (r.kind != tt::world::BallLogKind::kObservation) continue;
      ASSERT_TRUE(r.position.has_value());
      ++observed;
      if (const auto p = trueAt(s.index, r.t)) errors.push_back((*p - *r.position).norm());
    }
    EXPECT_GT(observed, 20) << "serve " << s.index;
    ASSERT_GT(errors.size(), 20U) << "serve " << s.index;
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    EXPECT_LT(errors[errors.size() / 2], 0.02) << "serve " << s.index
                                               << ": observations are not "
                                                  "where the true ball was at their world time";
  }
}

}  // namespace

// One run of the main job (about 15 s), checked three ways.
TEST_F(MainJob, ThreeServesEndToEnd) {
  {
    SCOPED_TRACE("every process ran and logged; the PNGs exist and are printed");
    checkProcessesLogsAndPlots(result_, out_);
  }
  {
    SCOPED_TRACE("the summary: 3 serves, the CAN bus, the latency stages");
    checkSummaryBusAndLatencyStages(result_, out_);
  }
  {
    SCOPED_TRACE("feedback covers every serve; observations follow the true ball");
    checkFeedbackAndObservations(result_, out_);
  }
}

// As on two hosts (--netns): vision_node and motion_node in two network
// namespaces, the link with TLS 1.3 and mutual certificates from a lab CA the
// job makes (issue 13). Two serves: the point is the link, not the play.
TEST(MainJobTwoHosts, TheLinkRunsTlsWithPinnedCertificatesBetweenTwoNamespaces) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root for ip netns (uid " << ::geteuid() << ")";
  if (runCommand("ip netns list").status != 0) GTEST_SKIP() << "no netns support here";
  const fs::path out =
      fs::temp_directory_path() / ("tt_main_job_netns_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const CommandResult run = runCommand("TT_BUILD_DIR=" + std::string(TT_BINARY_DIR) + " " +
                                       (kSource / "scripts/main_job.sh").string() +
                                       " --netns --serves 2 --seed 7 --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("link TLS 1.3 with mutual certificates"), std::string::npos)
      << run.output;
  for (const char* file : {"ca.pem", "motion_node.pem", "vision_node.pem"}) {
    EXPECT_TRUE(fs::exists(out / "tls" / file)) << file;
  }
  const std::string motion_log = slurp(out / "logs" / "motion_node.log");
  EXPECT_NE(motion_log.find("TLS 1.3, mutual certificates, 1 pinned producers"), std::string::npos)
      << motion_log;
  EXPECT_NE(motion_log.find("producer 'vision_node' (10.77.0.1:"), std::string::npos) << motion_log;
  EXPECT_NE(motion_log.find("TLS 1.3, pinned certificate) ready"), std::string::npos) << motion_log;
  int rows = 0;
  std::ifstream outcomes(out / "outcomes.csv");
  for (std::string line; std::getline(outcomes, line);) ++rows;
  EXPECT_EQ(rows, 3);  // header and 2 serves, each observed over the TLS link
  fs::remove_all(out);
}

TEST(MainJobTwoHosts, PlaintextWithoutNetnsIsAUsageError) {
  const CommandResult run = runCommand((kSource / "scripts/main_job.sh").string() + " --plaintext");
  EXPECT_EQ(run.status, 2) << run.output;
  EXPECT_NE(run.output.find("--plaintext needs --netns"), std::string::npos) << run.output;
}
