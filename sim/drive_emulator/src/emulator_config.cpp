#include "tt/drive_sim/emulator_config.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>

namespace tt::drive_sim {

namespace {

std::string resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? file : (std::filesystem::path(base_dir) / p).string();
}

// The drive keys: required under `drive`, optional per node in `joint_overrides`.
struct DriveDefaults {
  JointParams joint;
  double following_error_window_rad = 0;
  std::uint16_t following_error_timeout_ms = 0;
  double quick_stop_deceleration_rad_s2 = 0;
};

DriveDefaults readDrive(const config::Reader& r, const DriveDefaults* fallback) {
  DriveDefaults d = fallback ? *fallback : DriveDefaults{};
  // Required in the defaults block, optional in an override.
  auto num = [&](const char* key, double current, double lo, double hi) {
    return fallback ? r.getOr<double>(key, current, lo, hi) : r.get<double>(key, lo, hi);
  };
  JointParams& j = d.joint;
  j.motor_inertia_kgm2 = num("motor_inertia_kgm2", j.motor_inertia_kgm2, 1e-8, 1.0);
  j.load_inertia_kgm2 = num("load_inertia_kgm2", j.load_inertia_kgm2, 0.0, 100.0);
  j.viscous_friction_nms = num("viscous_friction_nms", j.viscous_friction_nms, 0.0, 1e3);
  j.coulomb_friction_nm = num("coulomb_friction_nm", j.coulomb_friction_nm, 0.0, 1e3);
  j.torsional_stiffness_nm_per_rad =
      num("torsional_stiffness_nm_per_rad", j.torsional_stiffness_nm_per_rad, 0.0, 1e7);
  j.torsional_damping_nms_per_rad =
      num("torsional_damping_nms_per_rad", j.torsional_damping_nms_per_rad, 0.0, 1e5);
  j.torque_constant_nm_per_a =
      num("torque_constant_nm_per_a", j.torque_constant_nm_per_a, 1e-4, 100.0);
  j.rated_current_a = num("rated_current_a", j.rated_current_a, 1e-3, 1e3);
  j.peak_current_a = num("peak_current_a", j.peak_current_a, 1e-3, 1e3);
  j.i2t_limit_a2s = num("i2t_limit_a2s", j.i2t_limit_a2s, 0.0, 1e6);
  j.max_motor_speed_rad_s = num("max_motor_speed_rad_s", j.max_motor_speed_rad_s, 1.0, 1e5);
  j.current_loop_time_constant_s =
      num("current_loop_time_constant_s", j.current_loop_time_constant_s, 1e-6, 0.1);
  j.velocity_bandwidth_hz = num("velocity_bandwidth_hz", j.velocity_bandwidth_hz, 0.1, 5000.0);
  j.position_bandwidth_hz = num("position_bandwidth_hz", j.position_bandwidth_hz, 0.1, 1000.0);
  j.substep_s = num("substep_s", j.substep_s, 1e-6, 1e-3);
  j.brake_when_disabled = fallback ? r.getOr<bool>("brake_when_disabled", j.brake_when_disabled)
                                   : r.get<bool>("brake_when_disabled");
  d.following_error_window_rad =
      num("following_error_window_rad", d.following_error_window_rad, 0.0, 10.0);
  d.following_error_timeout_ms = static_cast<std::uint16_t>(
      num("following_error_timeout_ms", d.following_error_timeout_ms, 0.0, 65535.0));
  d.quick_stop_deceleration_rad_s2 =
      num("quick_stop_deceleration_rad_s2", d.quick_stop_deceleration_rad_s2, 0.01, 1e5);
  if (j.peak_current_a < j.rated_current_a) {
    r.fail("peak_current_a", "must not be below rated_current_a");
  }
  if (j.velocity_bandwidth_hz < 2.0 * j.position_bandwidth_hz) {
    r.fail("velocity_bandwidth_hz", "must be at least twice position_bandwidth_hz (cascade)");
  }
  return d;
}

// Ready posture by joint name from robot.yaml (robot.joints[*].name, ready).
std::map<std::string, double> readPosture(const std::string& path) {
  std::map<std::string, double> posture;
  const auto root = config::Reader::loadFile(path);
  for (const config::Reader& j : root.child("robot").list("joints")) {
    posture[j.get<std::string>("name")] = j.get<double>("ready");
  }
  return posture;  // no finish(): the rest of robot.yaml belongs to the arm model
}

}  // namespace

FaultInjection parseFaultInjection(const config::Reader& e) {
  FaultInjection f;
  const std::string kind = e.getEnum("kind", {"silent", "tpdo_delay", "tpdo_drop", "fault"});
  f.node = static_cast<std::uint8_t>(e.get<int>("node", 1, 127));
  f.at = fromSeconds(e.get<double>("at_s", 0.0, 1e6));
  if (kind == "fault") {
    f.kind = FaultKind::fault;
    f.code = static_cast<std::uint16_t>(e.getOr<int>("code", kEmcyGeneric, 1, 0xFFFF));
  } else {
    f.kind = kind == "silent"       ? FaultKind::silent
             : kind == "tpdo_delay" ? FaultKind::tpdo_delay
                                    : FaultKind::tpdo_drop;
    f.duration = fromSeconds(e.getOr<double>("duration_s", 0.0, 0.0, 1e6));
    if (f.kind == FaultKind::tpdo_delay) {
      f.delay = fromMicros(e.get<double>("delay_us", 1.0, 1e6));
    }
  }
  return f;
}

FaultInjection parseFaultFlag(std::string_view spec) {
  // "a=1,b=2" -> "{a: 1, b: 2}", then the same checks as the config file.
  std::string yaml = "{";
  std::size_t start = 0;
  while (start <= spec.size()) {
    std::size_t end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    const std::string_view item = spec.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      throw config::ConfigError("--inject '" + std::string(spec) + "': expected key=value, got '" +
                                std::string(item) + "'");
    }
    if (yaml.size() > 1) yaml += ", ";
    yaml += std::string(item.substr(0, eq)) + ": " + std::string(item.substr(eq + 1));
    start = end + 1;
  }
  yaml += "}";
  const auto root = config::Reader::fromString(yaml, "--inject '" + std::string(spec) + "'");
  FaultInjection f = parseFaultInjection(root);
  root.finish();
  return f;
}

EmulatorConfig loadEmulatorConfig(const std::string& path) {
  const auto root = config::Reader::loadFile(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const auto emu = root.child("drive_emulator");
  EmulatorConfig out;

  // Node ids, gear ratios, encoders: the motion node's file.
  const std::string can_path = resolve(dir, emu.get<std::string>("can_config"));
  const auto can_root = config::Reader::loadFile(can_path);
  const std::string iface = emu.get<std::string>("interface");
  out.interface = iface.empty() ? can_root.child("can").get<std::string>("interface") : iface;
  out.poll_period = fromMillis(emu.get<double>("poll_period_ms", 0.05, 100.0));
  const Nanos sdo_timeout = fromMillis(emu.get<double>("sdo_timeout_ms", 1.0, 60000.0));

  std::map<std::string, double> posture;
  const std::string posture_file = emu.get<std::string>("initial_posture_file");
  if (!posture_file.empty()) posture = readPosture(resolve(dir, posture_file));

  const std::vector<int> only = emu.getVector<int>("nodes");
  const DriveDefaults defaults = readDrive(emu.child("drive"), nullptr);
  std::map<int, DriveDefaults> overrides;
  for (const config::Reader& o : emu.list("joint_overrides")) {
    const int node = o.get<int>("node_id", 1, 127);
    if (!overrides.emplace(node, readDrive(o, &defaults)).second) {
      o.fail("node_id", "appears twice in joint_overrides");
    }
  }

  std::set<int> present;
  for (const config::Reader& j : can_root.list("joints")) {
    const int node = j.get<int>("node_id", 1, 127);
    present.insert(node);
    if (!only.empty() && std::find(only.begin(), only.end(), node) == only.end()) continue;
    const auto it = overrides.find(node);
    const DriveDefaults& d = it != overrides.end() ? it->second : defaults;
    DriveConfig c;
    c.node_id = static_cast<std::uint8_t>(node);
    c.joint = d.joint;
    c.joint.gear_ratio = j.get<double>("gear_ratio", 1e-3, 1e5);
    c.joint.counts_per_rev = j.get<std::int64_t>("encoder_counts_per_rev", 1, 1LL << 30);
    const int direction = j.get<int>("direction", -1, 1);
    const auto offset = j.get<std::int64_t>("zero_offset_counts", INT32_MIN, INT32_MAX);
    const std::string name = j.get<std::string>("name");
    const double counts_per_rad = countsPerJointRad(c.joint);
    // The master reads counts = direction * angle * k + offset: start the
    // drive where the master will see the configured joint angle.
    const double angle = posture.count(name) ? posture[name] : 0.0;
    c.initial_joint_angle_rad =
        (direction * angle * counts_per_rad + static_cast<double>(offset)) / counts_per_rad;
    c.following_error_window =
        static_cast<std::uint32_t>(std::llround(d.following_error_window_rad * counts_per_rad));
    if (d.following_error_window_rad == 0) c.following_error_window = 0xFFFFFFFFu;
    c.following_error_timeout_ms = d.following_error_timeout_ms;
    c.quick_stop_deceleration = static_cast<std::uint32_t>(std::min<double>(
        std::llround(d.quick_stop_deceleration_rad_s2 * counts_per_rad), UINT32_MAX));
    c.sdo_timeout = sdo_timeout;
    c.device_name = ("tt-drive-sim " + name).substr(0, kMaxEntryBytes);
    out.drives.push_back(c);
  }
  for (int node : only) {
    if (!present.count(node)) {
      emu.fail("nodes", "names node " + std::to_string(node) + ", which is not in " + can_path);
    }
  }
  for (const auto& [node, unused] : overrides) {
    if (!present.count(node)) {
      emu.fail("joint_overrides",
               "names node " + std::to_string(node) + ", which is not in " + can_path);
    }
  }
  for (const config::Reader& f : emu.list("faults")) out.faults.push_back(parseFaultInjection(f));
  root.finish();
  return out;
}

}  // namespace tt::drive_sim
