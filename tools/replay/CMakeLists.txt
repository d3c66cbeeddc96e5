# tt_replay: streams recorded, CSV or generated tracks to a motion_node.
tt_library(tt_replay_serve SOURCES src/serve_track.cpp DEPS tt_link tt_ball tt_core)
tt_executable(tt_replay SOURCES main.cpp DEPS tt_replay_serve tt_link CLI11::CLI11 fmt::fmt)
