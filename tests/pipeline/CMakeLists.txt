# The motion_node pipeline: config, plan hand-over, state machine, re-planning,
# unreachable balls; closed loop with the servo and the emulated drives.
tt_test(tt_pipeline_tests SOURCES pipeline_test.cpp mailbox_test.cpp DEPS tt_pipeline LABELS unit)
# The drive emulator lives in sim/.
if(TARGET tt_drive_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_test.cpp)
  tt_test(tt_pipeline_closed_loop_tests SOURCES closed_loop_test.cpp
    DEPS tt_pipeline tt_drive_sim LABELS unit TIMEOUT 300)
endif()
# The real motion_node binary with --pipeline.
if(TARGET motion_node)
  tt_test(tt_motion_node_pipeline_tests SOURCES motion_node_pipeline_test.cpp
    LABELS integration TIMEOUT 60)
  target_compile_definitions(tt_motion_node_pipeline_tests PRIVATE
    MOTION_NODE_BIN="$<TARGET_FILE:motion_node>")
  add_dependencies(tt_motion_node_pipeline_tests motion_node)
endif()
