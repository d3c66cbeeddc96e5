# vision_node on world_sim's serves (--source world): the world paths of
# sim/synthetic_stereo against sim/world's truth files, and the vision job
# end to end on the world clock (epoch file, no ball between serves).
if(TARGET tt_synthetic_stereo AND TARGET tt_world_core)
  tt_test(tt_world_paths_tests SOURCES world_paths_test.cpp
    DEPS tt_synthetic_stereo tt_world_core)
  tt_test(tt_vision_world_tests SOURCES vision_world_test.cpp
    DEPS tt_vision_app tt_world_core LABELS integration TIMEOUT 600)
  # The command line as the main job starts it.
  tt_test(tt_vision_world_cli_tests SOURCES vision_world_cli_test.cpp
    DEPS tt_world_core LABELS integration TIMEOUT 600)
  add_dependencies(tt_vision_world_cli_tests vision_node)
  target_compile_definitions(tt_vision_world_cli_tests PRIVATE
    TT_VISION_NODE="$<TARGET_FILE:vision_node>")
endif()
