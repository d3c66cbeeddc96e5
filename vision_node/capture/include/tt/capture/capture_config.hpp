// config/capture.yaml: pairing and live-camera settings.
#pragma once

#include <string>

#include "tt/capture/live_source.hpp"
#include "tt/capture/pair_assembler.hpp"

namespace tt::config {
class Reader;
}

namespace tt::capture {

struct CaptureConfig {
  PairingSettings pairing;
  LiveCameraSettings live;
};

/// Reads the `pairing` and `live` mappings (does not call finish()).
CaptureConfig readCaptureConfig(const config::Reader& root);
/// Loads a whole capture.yaml and rejects unknown keys.
CaptureConfig loadCaptureConfig(const std::string& path);

}  // namespace tt::capture
