#include "tt/synthetic_stereo/render_settings.hpp"

#include "tt/core/config.hpp"

namespace tt::synthetic_stereo {

RenderSettings readRenderSettings(const config::Reader& root) {
  const config::Reader r = root.child("render");
  RenderSettings s;
  s.fps = r.get<double>("fps", 1.0, 1000.0);
  s.exposure_s = r.get<double>("exposure_ms", 0.01, 50.0) * 1e-3;
  if (s.exposure_s >= 1.0 / s.fps) {
    r.fail("exposure_ms", "must be shorter than the frame period 1/fps");
  }
  s.noise_sigma = r.get<double>("noise_sigma", 0.0, 50.0);
  s.ball_colour = r.getEnum("ball_colour", {"orange", "white"}) == "white" ? BallColour::kWhite
                                                                           : BallColour::kOrange;
  s.ball_radius = r.get<double>("ball_radius_m", 0.005, 0.1);
  s.ambient_light = r.get<double>("ambient_light", 0.0, 1.0);
  s.spatial_samples = r.get<int>("spatial_samples", 1, 8);
  s.time_samples = r.get<int>("time_samples", 1, 16);
  s.static_distractors = r.get<bool>("static_distractors");
  s.skin_blob = r.get<bool>("skin_blob");
  s.noise_variants = r.get<int>("noise_variants", 1, 64);
  s.seed = static_cast<std::uint64_t>(r.get<int>("seed", 0, 1 << 30));
  s.drop_probability = r.get<double>("drop_probability", 0.0, 0.5);
  s.timestamp_jitter_s = r.get<double>("timestamp_jitter_ms", 0.0, 4.0) * 1e-3;
  return s;
}

RenderSettings loadRenderSettings(const std::string& path) {
  const config::Reader root = config::Reader::loadFile(path);
  RenderSettings s = readRenderSettings(root);
  root.finish();
  return s;
}

}  // namespace tt::synthetic_stereo
