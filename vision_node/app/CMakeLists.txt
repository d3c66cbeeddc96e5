# tt_vision_app: the vision_node job (source -> pairing -> detection with ROI
# tracking -> triangulation -> link producer); vision_node: its thin main.
# The synthetic source comes from sim/ when that is built (not in the
# sanitizer flavour): generator expressions resolve it at generate time.
tt_library(tt_vision_app
  SOURCES src/ball_tracker.cpp src/vision_pipeline.cpp src/source_factory.cpp src/world_epoch.cpp
          src/app.cpp
  DEPS tt_capture tt_detection tt_stereo tt_link tt_wire tt_camera tt_core fmt::fmt
  PRIVATE_DEPS $<TARGET_NAME_IF_EXISTS:tt_synthetic_stereo> $<TARGET_NAME_IF_EXISTS:tt_ball>)
target_compile_definitions(tt_vision_app PRIVATE
  TT_HAVE_SYNTHETIC_STEREO=$<TARGET_EXISTS:tt_synthetic_stereo>)
tt_executable(vision_node SOURCES main.cpp DEPS tt_vision_app CLI11::CLI11)
target_compile_definitions(vision_node PRIVATE TT_DEFAULT_CONFIG_DIR="${TT_CONFIG_DIR}")
