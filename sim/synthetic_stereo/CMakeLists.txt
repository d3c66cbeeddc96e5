# tt_synthetic_stereo: renders the ball along a trajectory through the
# calibrated rig (distortion, motion blur, shading, noise, scene, distractors)
# and serves it as a capture::FrameSource with ground truth; world_paths reads
# world_sim's truth files (tt_world_core) so the cameras show its serves.
tt_library(tt_synthetic_stereo
  SOURCES src/ball_path.cpp src/render_settings.cpp src/stereo_renderer.cpp src/synthetic_source.cpp
          src/evaluator.cpp src/serve_paths.cpp src/world_paths.cpp
  DEPS tt_capture tt_camera tt_ball tt_core opencv_core fmt::fmt
  PRIVATE_DEPS tt_world_core)
