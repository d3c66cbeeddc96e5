// Settings of the synthetic stereo renderer and source
// (config/synthetic_stereo.yaml).
#pragma once

#include <cstdint>
#include <string>

namespace tt::config {
class Reader;
}

namespace tt::synthetic_stereo {

enum class BallColour { kOrange, kWhite };

struct RenderSettings {
  double fps = 125.0;         ///< trigger rate
  double exposure_s = 0.002;  ///< shutter time; motion blur spans it
  double noise_sigma = 2.0;   ///< Gaussian sensor noise, 8-bit levels, per channel
  BallColour ball_colour = BallColour::kOrange;
  double ball_radius = 0.02;  ///< m
  /// Share of the light on the ball that is diffuse (from everywhere); the
  /// rest comes from one lamp above. 0.5: a hall with many luminaires.
  double ambient_light = 0.5;
  int spatial_samples = 4;         ///< per pixel axis (4 -> 16 sub-pixel rays)
  int time_samples = 4;            ///< exposure instants per sub-pixel ray
  bool static_distractors = true;  ///< orange poster, disc and mat in the scene
  bool skin_blob = true;           ///< the opponent's moving hand (skin colour)
  int noise_variants = 8;          ///< pre-noised copies of the static scene
  std::uint64_t seed = 1;
  double drop_probability = 0.0;    ///< per camera per frame: the frame is lost
  double timestamp_jitter_s = 0.0;  ///< uniform +- jitter added to each stamp
};

/// Reads the `render` mapping; errors name file, key and value.
RenderSettings readRenderSettings(const config::Reader& root);
/// Loads a whole synthetic_stereo.yaml and rejects unknown keys.
RenderSettings loadRenderSettings(const std::string& path);

}  // namespace tt::synthetic_stereo
