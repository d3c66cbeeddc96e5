# motion_node: a thin main over tt_motion_app (the run loop and its components).
tt_library(tt_motion_app
  SOURCES src/motion_node.cpp src/options.cpp
  DEPS tt_link tt_core CLI11::CLI11 fmt::fmt)
tt_executable(motion_node SOURCES main.cpp DEPS tt_motion_app)
