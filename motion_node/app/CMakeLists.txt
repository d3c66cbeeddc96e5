# motion_node: a thin main over tt_motion_app (the run loop and its components).
tt_library(tt_motion_app
  SOURCES src/motion_node.cpp src/options.cpp
  DEPS tt_link tt_core CLI11::CLI11 fmt::fmt)
# The servo loop over CAN as a component (issue 6); in-process emulated drives
# for "--can-bus sim" when the simulators are built.
tt_library(tt_motion_servo SOURCES src/servo_component.cpp DEPS tt_motion_app tt_servo spdlog::spdlog)
if(TT_BUILD_TOOLS)
  target_link_libraries(tt_motion_servo PRIVATE tt_drive_sim)
  target_compile_definitions(tt_motion_servo PRIVATE TT_WITH_DRIVE_SIM)
endif()
tt_executable(motion_node SOURCES main.cpp DEPS tt_motion_app tt_motion_servo)
