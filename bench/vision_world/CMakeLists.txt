# Table-printing benchmark of vision_node on world_sim's serves (--source
# world) in real time with a loopback link consumer; needs sim/.
if(TARGET tt_synthetic_stereo AND TARGET tt_world_core)
  tt_executable(tt_vision_world_bench SOURCES vision_world_bench.cpp
    DEPS tt_vision_app tt_synthetic_stereo tt_world_core tt_link CLI11::CLI11 fmt::fmt)
  target_compile_definitions(tt_vision_world_bench PRIVATE TT_CONFIG_DIR="${TT_CONFIG_DIR}")
endif()
