// The vision_node job: a frame source -> pair assembly -> VisionPipeline ->
// link producer, with per-stage timing and counts, and (synthetic source or a
// recording that carries truth) accuracy against ground truth.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "tt/capture/pair_assembler.hpp"
#include "tt/vision_app/vision_pipeline.hpp"

namespace tt::vision_app {

struct AppOptions {
  std::string config_dir;
  std::string source = "synthetic";  ///< synthetic | recorded | live | world
  std::string recording;             ///< folder, for --source recorded
  std::string record_to;             ///< optional: also write every frame here
  bool publish = true;               ///< send observations to a motion_node
  std::string motion_host;           ///< empty: config/link.yaml
  int motion_port = 0;               ///< 0: config/link.yaml
  int serves = 3;
  std::uint64_t seed = 1;
  bool realtime = false;
  double speed_min = 0.0;  ///< serve speed range override (m/s); 0: ball.yaml
  double speed_max = 0.0;
  double noise_sigma = -1.0;  ///< < 0: synthetic_stereo.yaml
  double drop_probability = -1.0;
  double ambient_light = -1.0;  ///< < 0: synthetic_stereo.yaml
  bool quiet = false;           ///< no progress lines
  /// --source world: folder of world_sim's serves.csv and truth.csv; the
  /// capture-clock instant of world t = 0 is written there (world_epoch.hpp).
  std::string world_dir;
  /// --source world, real time: world t = 0 this long after start-up, so a
  /// motion_node can connect before the first serve.
  double world_start_delay_s = 1.0;
  /// > 0: stop after this much session (world) time instead of at the end
  /// of the last serve (synthetic and world sources).
  double duration_s = 0.0;
  /// Keep every published-or-not observation in RunReport::observations.
  bool keep_observations = false;
  /// Optional CSV of every observation (written at exit; implies keeping them).
  std::string observations_out;
};

/// Sorted samples with percentiles.
struct Distribution {
  std::uint64_t count = 0;
  double p50 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
  double mean = 0.0;
  static Distribution of(std::vector<double> values);
};

struct Accuracy {
  std::uint64_t observations = 0;
  std::uint64_t false_observations = 0;
  std::uint64_t gross_errors = 0;
  std::uint64_t scored = 0;
  double rms_m = 0.0;
  double p50_m = 0.0;
  double p95_m = 0.0;
  double max_m = 0.0;
  std::array<double, 3> bias_m{};
  std::array<double, 3> rms_axis_m{};
  std::uint64_t detectable = 0;
  std::uint64_t detected = 0;
};

/// A serve of the world source: its ball is drawn in [start_s, end_s] of
/// world time.
struct ServeWindow {
  int serve = 0;
  double start_s = 0.0;
  double end_s = 0.0;
};

/// Observations per serve of the world source.
struct ServeCount {
  ServeWindow window;
  std::uint64_t observations = 0;
};

struct RunReport {
  std::string source;
  capture::PairingStats pairing;
  PipelineCounts counts;
  Distribution pair_ms;       ///< detection + triangulation, both images
  Distribution pair_roi_ms;   ///< pairs where both images had a prediction
  Distribution pair_full_ms;  ///< pairs searched whole (acquisition)
  Distribution triangulate_us;
  Distribution render_pair_ms;        ///< synthetic source only
  Distribution latency_ms;            ///< capture time -> publish() returned
  std::uint64_t source_overruns = 0;  ///< triggers lost: the job fell behind real time
  std::uint64_t published = 0;
  std::uint64_t publish_dropped = 0;
  std::optional<Accuracy> accuracy;
  /// --source world: capture-clock instant of world t = 0 and where it was written.
  std::optional<Nanos> world_epoch;
  std::string world_epoch_file;
  std::vector<ServeCount> per_serve;  ///< world source, in launch order
  /// With keep_observations / observations_out: every observation, in order.
  std::vector<wire::Observation> observations;
  double wall_s = 0.0;
  bool source_error = false;
  std::string error;
};

/// Runs the whole job; throws config::ConfigError / capture::SourceError at
/// start-up on bad configuration or an absent device.
RunReport runVision(const AppOptions& options);
/// CSV of observations: sequence,capture_time_ns,world_t_s,x,y,z,
/// position_sigma_m,reprojection_error_px (world_t_s empty without an epoch);
/// throws std::runtime_error naming the file.
void writeObservationsCsv(const std::string& path,
                          const std::vector<wire::Observation>& observations,
                          std::optional<Nanos> world_epoch);
/// The exit summary, human readable.
void printReport(const RunReport& report, std::ostream& out);

}  // namespace tt::vision_app
