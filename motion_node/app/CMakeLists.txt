# motion_node: a thin main over tt_motion_app (the run loop and its components).
tt_library(tt_motion_app
  SOURCES src/motion_node.cpp src/options.cpp src/csv_log.cpp src/json_text.cpp
  DEPS tt_link tt_core CLI11::CLI11 fmt::fmt)
# The servo loop over CAN as a component (issue 6); in-process emulated drives
# for "--can-bus sim" (sim/ is built in every flavour).
tt_library(tt_motion_servo SOURCES src/servo_component.cpp DEPS tt_motion_app tt_servo spdlog::spdlog
  PRIVATE_DEPS tt_drive_sim)
target_compile_definitions(tt_motion_servo PRIVATE TT_WITH_DRIVE_SIM)
# The ball pipeline as a component (issue 7, --pipeline).
tt_library(tt_motion_pipeline SOURCES src/pipeline_component.cpp
  DEPS tt_motion_app tt_pipeline fmt::fmt)
tt_executable(motion_node SOURCES main.cpp DEPS tt_motion_app tt_motion_servo tt_motion_pipeline)
