// A rally's logs (the folder of scripts/main_job.sh) as time-ordered
// messages for an MCAP file (tt_export_mcap, docs/viewer.md): the tt.v1
// messages (observations, predictions, plans, pipeline states, joint states;
// proto/tt/v1) and Foxglove's scene schemas (the ball, the table and the
// racket as scene entities, the arm's frames from our forward kinematics as
// transforms). Each message is a JSON object that mcap_writer.mjs encodes
// (protobuf for tt.v1 through protobufjs, JSON for Foxglove's) and writes
// with @mcap/core; log times are motion-clock nanoseconds, the clock of the
// logs.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tt/kinematics/arm_model.hpp"
#include "tt/world/motion_logs.hpp"
#include "tt/world/serve_plan.hpp"
#include "tt/world/world_config.hpp"
#include "tt/world/world_physics.hpp"

namespace tt::rally_export {

/// Thrown for a missing, torn or malformed input; what() names the file.
class RallyExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The logs of one rally folder.
struct RallyLogs {
  std::string dir;
  std::vector<tt::world::PlannedServe> serves;
  tt::world::FeedbackLog feedback;  ///< world clock
  std::vector<tt::world::BallLogRow> ball_log;
  std::int64_t epoch_motion_ns = 0;  ///< motion-clock time of world t = 0
  std::int64_t clock_offset_ns = 0;  ///< producer minus motion clock
  std::string producer;
  /// physics.yaml of the folder (world_sim serve's record of the physics
  /// the balls flew with); none in folders written before it existed.
  std::optional<tt::world::WorldPhysics> physics;
};

/// Reads serves.csv, feedback.csv, ball_log.csv, world_epoch_ns.txt and
/// motion_stats.json of `dir`. Throws RallyExportError naming the file when
/// one is missing or its last line is cut off (torn), and passes on the
/// readers' errors (file and line) for a malformed one.
RallyLogs readRallyLogs(const std::string& dir);

/// One channel of the file.
struct Channel {
  std::string topic;
  std::string schema;    ///< e.g. tt.v1.TrackEntry, foxglove.SceneUpdate
  std::string encoding;  ///< protobuf or json
};

/// One message: its channel (index into the channels), log time and the
/// message as JSON text (int64 fields as strings, as protobuf's JSON mapping).
struct Message {
  std::size_t channel = 0;
  std::int64_t log_time_ns = 0;
  std::string json;
};

struct RallyMessages {
  std::vector<Channel> channels;
  std::vector<Message> messages;  ///< sorted by log time (stable)
};

/// Rates of the derived channels (the logs' own rows are all kept).
struct ExportSettings {
  double scene_period_s = 0.01;  ///< ball, racket and the arm's transforms
};

/// Builds the messages of a rally: the ball's true flight with the physics
/// it flew with (logs.physics, else config's), the arm's frames by forward kinematics of the
/// measured joint positions.
RallyMessages rallyMessages(const RallyLogs& logs, const tt::world::WorldConfig& config,
                            const tt::kinematics::ArmModel& arm,
                            const ExportSettings& settings = {});

}  // namespace tt::rally_export
