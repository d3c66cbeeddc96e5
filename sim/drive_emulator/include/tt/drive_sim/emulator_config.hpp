// Loading the drive emulator's configuration: config/drive_emulator.yaml for
// the dynamics, limits and fault injection, and the motion node's
// config/can.yaml for node ids, gear ratios and encoder resolution (so both
// sides convert angles to counts the same way). Start-up only: throws
// tt::config::ConfigError naming file, key and value.
#pragma once

#include <string>
#include <string_view>

#include "tt/core/config.hpp"
#include "tt/drive_sim/emulator.hpp"

namespace tt::drive_sim {

/// Loads `path` (drive_emulator.yaml) and the files it names, relative to
/// its folder.
EmulatorConfig loadEmulatorConfig(const std::string& path);

/// One fault injection from a mapping with keys kind, node, at_s and, by
/// kind, duration_s, delay_us, code.
FaultInjection parseFaultInjection(const config::Reader& entry);

/// A fault injection from a command-line flag "kind=silent,node=3,at_s=2"
/// (the keys of parseFaultInjection). Throws ConfigError naming the flag.
FaultInjection parseFaultFlag(std::string_view spec);

}  // namespace tt::drive_sim
