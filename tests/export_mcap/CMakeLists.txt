# tt_export_mcap's file read back with the MCAP library (issue 14): node's
# test runner over the recorded rally of tests/viewer/data/rally.
if(TARGET tt_export_mcap)
  add_test(NAME tt_export_mcap_test
           COMMAND ${TT_NODE} --test --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/export_mcap_test.mjs)
  set_tests_properties(tt_export_mcap_test PROPERTIES
    LABELS integration
    TIMEOUT 300
    ENVIRONMENT "TT_EXPORT_MCAP=$<TARGET_FILE:tt_export_mcap>;TT_MCAP_NODE_MODULES=${TT_MCAP_NODE_MODULES};TT_CONFIG_DIR=${TT_CONFIG_DIR};TT_RALLY_FIXTURE=${CMAKE_SOURCE_DIR}/tests/viewer/data/rally")
endif()
