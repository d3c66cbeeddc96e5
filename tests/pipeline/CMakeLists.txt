# The motion_node pipeline: config, plan hand-over, state machine, re-planning,
# unreachable balls; closed loop with the servo and the emulated drives.
tt_test(tt_pipeline_tests SOURCES pipeline_test.cpp mailbox_test.cpp DEPS tt_pipeline LABELS unit)
# The drive emulator lives in sim/.
if(TARGET tt_drive_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_test.cpp)
  tt_test(tt_pipeline_closed_loop_tests SOURCES closed_loop_test.cpp
    DEPS tt_pipeline tt_drive_sim LABELS unit TIMEOUT 300)
endif()
